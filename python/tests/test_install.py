# SPDX-License-Identifier: MIT
"""make install-python puts the package, and only the package, where
Debian's python3 looks, and the installed copy draws."""
import os
import shutil
import subprocess
import sys

import support

CHILD = r"""
import sys, rasterd
assert rasterd.__file__.startswith(sys.argv[2]), rasterd.__file__
with rasterd.Connection(sys.argv[1]) as c:
    c.clear(0xFF336699)
    c.wait_presented(c.present(), 5)
    c.sync()
    print(hex(int.from_bytes(c.snapshot(0, 0, 1, 1), sys.byteorder)))
"""


def test_install_python(daemon, tmp_path):
    make = shutil.which("make")
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}
    dest = tmp_path / "root"
    subprocess.run([make, "-s", "-C", support.ROOT, f"B={support.BUILD}", "PREFIX=/usr",
                    f"DESTDIR={dest}", "install-python"], env=env, check=True,
                   capture_output=True, timeout=120)
    site = dest / "usr/lib/python3/dist-packages"
    installed = sorted(p.name for p in (site / "rasterd").iterdir())
    source = sorted(n for n in os.listdir(os.path.join(support.PYTHON_DIR, "rasterd"))
                    if n.endswith(".py"))
    assert installed == source and "__init__.py" in installed
    assert sorted(p.name for p in site.iterdir()) == ["rasterd"]
    child_env = dict(env, PYTHONPATH=str(site), RASTERD_LIBRARY=support.LIBRARY)
    out = subprocess.run([sys.executable, "-c", CHILD, daemon.socket, str(site)],
                         env=child_env, capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "0xff336699"
