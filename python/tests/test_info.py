# SPDX-License-Identifier: MIT
"""What the daemon says of itself: the handshake's caps and server_info()
against what the daemon binary prints and the spec it was started with."""
import subprocess

import rasterd
import support


def test_server_info_is_the_daemons_own(daemon, conn):
    assert conn.info.caps & rasterd.Caps.SERVER_INFO
    si = conn.server_info()
    printed = subprocess.run([support.RASTERD, "--version"], capture_output=True, text=True,
                             check=True).stdout.split()
    assert si.version in printed
    assert si.backend == f"mem:{daemon.width}x{daemon.height},file={daemon.dir}/fb"
    assert "mem" in si.backends and len(set(si.backends)) == len(si.backends)
