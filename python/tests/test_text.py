# SPDX-License-Identifier: MIT
"""Text: a font opened by path, by pattern, by bytes and by memfd draws the
same pixels; what measure reports bounds what text draws."""
import math
import os
import subprocess

import pytest

import rasterd
from support import H, W, pixels, show

BLACK = 0xFF000000


@pytest.fixture(scope="module")
def font_path():
    try:
        out = subprocess.run(["fc-match", "-f", "%{file}", "DejaVu Sans"], capture_output=True,
                             text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("fc-match is not installed")
    if "DejaVuSans" not in out:
        pytest.skip("DejaVu Sans is not installed (fonts-dejavu-core)")
    return out


def draw(conn, open_font):
    conn.clear(BLACK)
    open_font()
    conn.text(2, 30, "Hey, ffi", font=1, size=18)
    show(conn)
    return conn.snapshot()


def test_every_way_to_open_a_font_draws_alike(conn, font_path):
    with open(font_path, "rb") as f:
        data = f.read()
    by_path = draw(conn, lambda: conn.font_open(1, font_path))
    assert pixels(by_path).count(BLACK) < W * H
    assert draw(conn, lambda: conn.font_match(1, "DejaVu Sans")) == by_path
    assert draw(conn, lambda: conn.font_data(1, data)) == by_path
    assert draw(conn, lambda: conn.font_data(1, bytearray(data))) == by_path
    fd = os.memfd_create("font", os.MFD_ALLOW_SEALING)
    try:
        os.write(fd, data)
        import fcntl
        fcntl.fcntl(fd, fcntl.F_ADD_SEALS, fcntl.F_SEAL_SHRINK | fcntl.F_SEAL_GROW | fcntl.F_SEAL_WRITE)
        assert draw(conn, lambda: conn.font_memfd(1, fd)) == by_path
    finally:
        os.close(fd)
    conn.font_close(1)
    conn.text(0, 0, "gone", font=1)
    with pytest.raises(rasterd.StateRefused):
        conn.sync()


def test_measure_bounds_the_ink(conn):
    conn.font_match(3, "DejaVu Sans")
    style = rasterd.TextStyle(3, size=20)
    ext = conn.measure(4, 32, "Hello", style)
    assert ext.glyphs == 5 and ext.advance_x > 0 and ext.advance_y == 0
    assert ext.ascent > 0 and ext.descent > 0
    assert 4 <= ext.ink_x0 < ext.ink_x1 <= 4 + ext.advance_x + 1
    conn.clear(BLACK)
    conn.text(4, 32, "Hello", style)
    show(conn)
    p = pixels(conn.snapshot())
    inked = [(i % W, i // W) for i, v in enumerate(p) if v != BLACK]
    assert inked
    x0, y0 = math.floor(ext.ink_x0), math.floor(ext.ink_y0)
    x1, y1 = math.ceil(ext.ink_x1), math.ceil(ext.ink_y1)
    assert all(x0 <= x < x1 and y0 <= y < y1 for x, y in inked)
    # the ink reaches the box's sides
    assert min(x for x, _ in inked) == x0 and max(x for x, _ in inked) == x1 - 1
    spaces = conn.measure(0, 0, "   ", style)
    assert spaces.glyphs == 3 and spaces.ink_x0 > spaces.ink_x1


def test_rotated_text_measures_rotated(conn):
    conn.font_match(3, "DejaVu Sans")
    upright = conn.measure(0, 0, "Hello", font=3)
    a = math.pi / 2
    turned = conn.measure(0, 0, "Hello", font=3,
                          matrix=(math.cos(a), -math.sin(a), math.sin(a), math.cos(a)))
    assert abs(turned.advance_x) < 1e-9
    assert abs(turned.advance_y - upright.advance_x) < 1e-6


def test_centred_text_is_centred(conn):
    conn.font_match(3, "DejaVu Sans")
    start = conn.measure(32, 20, "Mid", font=3)
    centre = conn.measure(32, 20, "Mid", font=3, align="center")
    # shifted back by half the advance, to within the daemon's subpixel
    # placement (the shift comes out a whole quarter pixel)
    shift = start.ink_x0 - centre.ink_x0
    assert abs(shift - start.advance_x / 2) <= 0.125
    assert centre.ink_x1 - centre.ink_x0 == start.ink_x1 - start.ink_x0
