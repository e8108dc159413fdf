# SPDX-License-Identifier: MIT
"""numpy where it is importable: arrays in (points, texels) draw what lists
and bytes draw, snapshot_array equals snapshot (test_no_numpy.py: without it)."""
import pytest

from support import H, W, pixels, show

np = pytest.importorskip("numpy")


def test_snapshot_array_equals_bytes(conn):
    conn.clear(0xFF101010)
    conn.set_color((200, 100, 50))
    conn.polygon([(3.5, 2.25), (60.5, 20.75), (10.125, 44)])
    show(conn)
    arr = conn.snapshot_array()
    raw = conn.snapshot()
    assert arr.shape == (H, W) and arr.dtype == np.uint32
    assert arr.tobytes() == raw
    assert arr.ravel().tolist() == pixels(raw)
    part = conn.snapshot_array(5, 7, 11, 3)
    assert (part == arr[7:10, 5:16]).all()
    into = np.zeros((3, 11), dtype=np.uint32)
    conn.snapshot_into(into, 5, 7, 11, 3)
    assert (into == part).all()


def test_points_from_arrays_draw_as_lists(conn):
    pts = [(3.5, 2.25), (60.5, 20.75), (10.125, 44), (2, 30)]
    shots = []
    for form in (pts, np.array(pts), np.array(pts, dtype=np.float32),
                 np.array(pts, dtype=np.float64)[::1], np.array(pts).T.copy().T):
        conn.clear(0xFF000000)
        conn.polygon(form)
        conn.polyline(form, closed=True)
        show(conn)
        shots.append(conn.snapshot())
    assert all(s == shots[0] for s in shots)
    with pytest.raises(ValueError):
        conn.polygon(np.zeros((4, 3)))
    with pytest.raises(ValueError):
        conn.polygon(np.array([[0, 0], [1, np.nan], [2, 0]]))


def test_texture_from_an_array_is_its_texels(conn):
    rng = np.random.default_rng(16)
    tex = (rng.integers(0, 1 << 24, size=(9, 13), dtype=np.uint32) | np.uint32(0xFF000000))
    conn.clear(0xFF000000)
    conn.texture(1, tex)                       # width and height from the shape
    conn.image(1, 2, 3)
    show(conn)
    assert (conn.snapshot_array(2, 3, 13, 9) == tex).all()


def test_non_contiguous_texels_are_refused(conn):
    tex = np.zeros((4, 8), dtype=np.uint32)
    with pytest.raises(ValueError, match="contiguous"):
        conn.texture(1, tex[:, ::2])
