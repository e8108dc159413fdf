# SPDX-License-Identifier: MIT
"""examples/animate.py runs for a few frames against the daemon, each one
presented and waited for."""
import os
import subprocess
import sys

import support

EXAMPLE = os.path.join(support.PYTHON_DIR, "examples", "animate.py")


def test_animate_presents_every_frame(daemon):
    env = dict(os.environ, PYTHONPATH=support.PYTHON_DIR, RASTERD_LIBRARY=support.LIBRARY)
    out = subprocess.run([sys.executable, EXAMPLE, "--frames", "5", "--socket", daemon.socket],
                         env=env, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("animate: 5 frames, ") and out.stdout.endswith(" Hz\n")


def test_animate_refuses_negative_frames(daemon):
    out = subprocess.run([sys.executable, EXAMPLE, "--frames", "-1", "--socket", daemon.socket],
                         env=dict(os.environ, PYTHONPATH=support.PYTHON_DIR),
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "--frames" in out.stderr
