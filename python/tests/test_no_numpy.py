# SPDX-License-Identifier: MIT
"""Without numpy (blocked in a child interpreter) everything but arrays
works and snapshot_array says why not; importing rasterd imports no numpy."""
import os
import subprocess
import sys

import support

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
