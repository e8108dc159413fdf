# SPDX-License-Identifier: MIT
"""numpy where it is importable: arrays in (points, texels) draw what lists
and bytes draw, snapshot_array equals snapshot; and without numpy (blocked
in a child interpreter) the rest works and snapshot_array says why not."""
import os
import subprocess
import sys

import pytest

import support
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


CHILD = r"""
import sys
sys.modules["numpy"] = None          # import numpy raises ImportError
import array, rasterd
with rasterd.Connection(sys.argv[1]) as c:
    c.clear(0xFF000000)
    c.polygon([(1, 1), (30, 2), (5, 20)])
    c.texture(1, array.array("I", [0xFF00FF00] * 4), 2, 2)
    c.image(1, 40, 40)
    c.wait_presented(c.present(), 5)
    c.sync()
    shot = c.snapshot()
    assert len(shot) == c.info.width * c.info.height * 4
    assert shot[(40 * c.info.width + 40) * 4:][:4] == (0xFF00FF00).to_bytes(4, sys.byteorder)
    try:
        c.snapshot_array()
    except ImportError as e:
        assert "numpy" in str(e)
    else:
        raise AssertionError("snapshot_array without numpy")
print("drawn without numpy")
"""


def test_everything_but_arrays_works_without_numpy(daemon):
    env = dict(os.environ, PYTHONPATH=support.PYTHON_DIR, RASTERD_LIBRARY=support.LIBRARY)
    out = subprocess.run([sys.executable, "-c", CHILD, daemon.socket], env=env,
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "drawn without numpy"


def test_importing_rasterd_does_not_import_numpy():
    out = subprocess.run([sys.executable, "-c",
                          "import sys, rasterd; print('numpy' in sys.modules)"],
                         env=dict(os.environ, PYTHONPATH=support.PYTHON_DIR),
                         capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "False", out.stderr
