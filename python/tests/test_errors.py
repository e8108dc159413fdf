# SPDX-License-Identifier: MIT
"""Errors: refusals raised by sync naming the request, round trips raising
at once, wrong arguments refused in Python before anything is queued,
lost connections, closed connections."""
import errno
import gc
import os
import socket
import sys

import pytest

import rasterd
from support import show

RED, BLACK = (0xFFFF0000).to_bytes(4, sys.byteorder), (0xFF000000).to_bytes(4, sys.byteorder)


def test_sync_names_the_refused_request(conn):
    conn.clear(0xFF000000)
    conn.rect(1, 1, 2, 2)
    conn.image(99, 0, 0, 4, 4)          # no texture 99: refused
    refused_at = conn.last_request
    conn.rect(3, 3, 2, 2)
    conn.image(98, 0, 0, 4, 4)          # refused too, but only the first is reported
    with pytest.raises(rasterd.StateRefused) as e:
        conn.sync()
    err = e.value
    assert isinstance(err, rasterd.RefusedError) and isinstance(err, rasterd.RasterdError)
    assert err.request == refused_at and err.call == "image"
    assert err.code == rasterd.Refusal.STATE and err.errno == errno.EBADFD
    assert "texture 99" in err.message
    assert f"request {refused_at} (image) refused" in str(err)
    conn.sync()                          # reported once; the connection goes on
    conn.rect(0, 0, 1, 1)
    show(conn)


def test_invalid_utf8_is_refused_naming_text(conn):
    conn.font_match(1, "DejaVu Sans")
    conn.text(2, 20, b"ok \xff bad", font=1)
    at = conn.last_request
    with pytest.raises(rasterd.InvalidValue) as e:
        conn.sync()
    assert e.value.request == at and e.value.call == "text"
    assert e.value.code == rasterd.Refusal.VALUE and "3" in e.value.message


def test_round_trips_raise_their_refusal_at_once(conn):
    conn.font_match(1, "DejaVu Sans")
    with pytest.raises(rasterd.StateRefused) as e:
        conn.measure(0, 0, "x", font=2)          # font 2 not open
    assert e.value.call == "measure" and e.value.request == conn.last_request
    with pytest.raises(rasterd.InvalidValue) as e:
        conn.snapshot(10000, 10000, 4, 4)        # wholly outside the display
    assert e.value.call == "snapshot" and e.value.request == conn.last_request
    conn.sync()                                   # neither is reported again


def test_quad_not_convex_is_refused(conn):
    conn.texture(1, None, 2, 2)
    conn.image_quad(1, [(0, 0), (10, 10), (10, 0), (0, 10)])
    with pytest.raises(rasterd.InvalidValue) as e:
        conn.sync()
    assert e.value.call == "image_quad"


def test_a_request_over_the_message_limit_is_the_librarys(conn):
    before = conn.last_request
    n = conn.info.max_message // 16 + 1          # float64 points: 16 bytes each
    with pytest.raises(rasterd.LibraryError) as e:
        conn.polyline([(i + 0.1, 0.1) for i in range(n)])
    assert e.value.errno == errno.E2BIG and e.value.call == "polyline" and e.value.request == 0
    assert conn.last_request == before
    conn.sync()


@pytest.mark.parametrize("call, args, exc", [
    ("set_color", (1.5,), TypeError),
    ("set_color", (-1,), ValueError),
    ("set_color", (1 << 32,), ValueError),
    ("set_color", ((256, 0, 0),), ValueError),
    ("set_color", ((1, 2),), ValueError),
    ("set_color", (True,), TypeError),
    ("set_aa", ("supersample16",), ValueError),
    ("set_aa", (99,), ValueError),
    ("set_stroke", (-1,), ValueError),
    ("set_stroke", (2, "butt", "miter", 0.5), ValueError),
    ("set_stroke", (1e39,), ValueError),
    ("set_clip", (0, 0, -1, 1), ValueError),
    ("set_clip", (0.5, 0, 1, 1), TypeError),
    ("line", (0, 0, float("nan"), 1), ValueError),
    ("line", (0, 0, "1", 1), TypeError),
    ("rect", (0, 0, -1, 1), ValueError),
    ("polyline", ([(0, 0), (1,)],), TypeError),
    ("polyline", ("0 0 1 1",), TypeError),
    ("polygon", ([(0, 0), (1, float("inf")), (2, 0)],), ValueError),
    ("mesh", ([(0, 0), (1, 0)],), ValueError),                  # not a multiple of 3
    ("mesh", ([(0, 0), (1, 0), (0, 1)], [0, 1, 3]), ValueError),  # index past the vertices
    ("mesh", ([rasterd.Vertex(0, 0, 1), rasterd.Vertex(1, 0), rasterd.Vertex(0, 1)],), ValueError),
    ("mesh", ([rasterd.Vertex(0, 0, w=0), rasterd.Vertex(1, 0, w=1), rasterd.Vertex(0, 1, w=1)],),
     ValueError),
    ("texture", (0, None, 1, 1), ValueError),
    ("texture", (1, None, 0, 1), ValueError),
    ("texture", (1, None, 16385, 1), ValueError),
    ("texture", (1, b"\0" * 15, 2, 2), ValueError),             # 16 bytes needed
    ("texture", (1, b"\0" * 16, 2, 2, "rgb888"), ValueError),
    ("texture", (1, "texels", 2, 2), TypeError),
    ("texture", (1, b"\0" * 16, 2, 2, "argb8888", 4), ValueError),  # stride < row
    ("image", (7, 0, 0), ValueError),                           # size unknown here
    ("snapshot", (0, 0, 4, None), ValueError),
    ("snapshot", (0, 0, 0, 0), ValueError),
    ("wait_presented", (5,), ValueError),                       # not presented yet
    ("motion", ([[(0, 0), (1, 0), (0, 1)]], 0), ValueError),
    ("motion", ([[(0, 0), (1, 0), (0, 1)]], 1, "regular", 0, (0, 0), (0, 0, 0, 0)), ValueError),
    ("flood", (0, 0, "seed", 6), ValueError),
    ("set_stencil", (True, "always", 256), ValueError),
    ("set_stencil", (1, "always"), TypeError),
    ("free_buffers", (0x10,), ValueError),
    ("subscribe", (["input", "touch"],), ValueError),
    ("set_brightness", (101,), ValueError),
    ("font_open", (1, "relative/font.ttf"), ValueError),
    ("font_open", (0, "/font.ttf"), ValueError),
    ("font_match", (1, ""), ValueError),
    ("font_data", (1, b""), ValueError),
    ("text", (0, 0, "hi"), TypeError),                          # no font
    ("text", (0, 0, 5, None), TypeError),
    ("text", (0, 0, "hi", rasterd.TextStyle(1, size=0)), ValueError),
    ("text", (0, 0, "x" * (64 << 10 | 1), rasterd.TextStyle(1)), ValueError),
    ("text", (0, 0, "hi", rasterd.TextStyle(1, language="toolongtag")), ValueError),
    ("text", (0, 0, "hi", rasterd.TextStyle(1, align="middle")), ValueError),
])
def test_bad_arguments_raise_before_anything_is_queued(conn, call, args, exc):
    before = conn.last_request
    with pytest.raises(exc) as e:
        getattr(conn, call)(*args)
    assert str(e.value)
    assert conn.last_request == before
    conn.sync()


def test_unknown_names_list_the_valid_ones(conn):
    with pytest.raises(ValueError, match="grid16") as e:
        conn.set_aa("supersample16")
    assert "unknown aa mode 'supersample16'" in str(e.value)


def test_connect_error_names_the_socket(tmp_path):
    path = str(tmp_path / "none")
    with pytest.raises(rasterd.ConnectError) as e:
        rasterd.Connection(path)
    assert e.value.errno == errno.ENOENT and path in str(e.value)
    with pytest.raises(TypeError):
        rasterd.Connection(5)


def test_default_socket_comes_from_the_environment(daemon, monkeypatch):
    monkeypatch.setenv("RASTERD_SOCKET", daemon.socket)
    with rasterd.Connection() as c:
        assert c.info.width == daemon.width


def test_connect_over_a_descriptor(daemon):
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.connect(daemon.socket)
    with rasterd.Connection.from_fd(s.detach()) as c:
        c.clear(0xFF0000FF)
        show(c)
        assert c.snapshot(0, 0, 1, 1) == (0xFF0000FF).to_bytes(4, sys.byteorder)


def test_a_lost_connection_is_fatal(daemon):
    c = rasterd.Connection(daemon.socket)
    daemon.stop()
    with pytest.raises(rasterd.ConnectionLost) as e:
        for _ in range(100):
            c.rect(0, 0, 1, 1)
            c.sync()
    assert isinstance(e.value, rasterd.FatalError) and e.value.errno == errno.ECONNRESET
    with pytest.raises(rasterd.ConnectionLost):
        c.present()                      # sticky
    c.close()


def test_close_once_then_refuse(daemon):
    c = rasterd.Connection(daemon.socket)
    with c:
        pass
    assert c.closed
    c.close()                            # a second close does nothing
    with pytest.raises(ValueError, match="closed"):
        c.rect(0, 0, 1, 1)
    with pytest.raises(ValueError, match="closed"):
        c.fileno()


def test_wait_timeout_is_a_timeout_error():
    assert issubclass(rasterd.WaitTimeout, TimeoutError)
    e = rasterd.WaitTimeout(errno.ETIMEDOUT, "wait_presented")
    assert "wait_presented" in str(e) and os.strerror(errno.ETIMEDOUT) in str(e)


def test_a_dropped_connection_disconnects(daemon):
    """A Connection nobody holds any more is disconnected: the daemon drops its layer."""
    c = rasterd.Connection(daemon.socket)
    c.clear(0xFFFF0000)
    show(c)
    with rasterd.Connection(daemon.socket) as watcher:
        assert watcher.snapshot(0, 0, 1, 1) == RED
        del c
        gc.collect()
        for _ in range(500):
            watcher.sync()
            if watcher.snapshot(0, 0, 1, 1) != RED:
                break
        assert watcher.snapshot(0, 0, 1, 1) == BLACK
