#!/bin/sh
# SPDX-License-Identifier: MIT
# Make sure the host has what the VM suite needs (installing it from Debian's
# archive when missing), then extract the guest kernel as an ELF vmlinux for
# QEMU's PVH entry. Prints the kernel release on stdout.
# usage: vm/kernel.sh OUTDIR
set -eu
out=$1
mkdir -p "$out"

need=""
command -v qemu-system-x86_64 >/dev/null || need="$need qemu-system-x86"
[ -x /bin/busybox ] || need="$need busybox-static"
command -v cpio >/dev/null || need="$need cpio"
command -v zstd >/dev/null || need="$need zstd"
command -v xz >/dev/null || need="$need xz-utils"
command -v python3 >/dev/null || need="$need python3"
command -v depmod >/dev/null || need="$need kmod"

# The newest Debian 6.12 kernel for bookworm; its fbdev panning reaches the screen.
kver=$(ls /lib/modules 2>/dev/null | grep -E '^6\.12\.[0-9]+\+deb12-amd64$' | sort -V | tail -1)
if [ -z "$kver" ] || [ ! -f "/boot/vmlinuz-$kver" ]; then
	pkg=$(apt-cache search --names-only '^linux-image-6\.12\.[0-9]+\+deb12-amd64-unsigned$' |
	      awk '{print $1}' | sort -V | tail -1)
	if [ -z "$pkg" ]; then
		echo "vm: no linux-image-6.12.*+deb12-amd64-unsigned in the archive (apt-get update?)" >&2
		exit 1
	fi
	need="$need $pkg"
fi
if [ -n "$need" ]; then
	echo "vm: installing$need" >&2
	DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $need >&2
fi
kver=$(ls /lib/modules | grep -E '^6\.12\.[0-9]+\+deb12-amd64$' | sort -V | tail -1)

# The bzImage carries the kernel as a zstd stream; decompress it from its magic on.
vmlinux="$out/vmlinux-$kver"
if [ ! -s "$vmlinux" ]; then
	python3 - "/boot/vmlinuz-$kver" "$vmlinux" <<'PY'
import subprocess, sys
data = open(sys.argv[1], 'rb').read()
off = data.find(b'\x28\xb5\x2f\xfd')
if off < 0:
    sys.exit('vm: no zstd stream in ' + sys.argv[1])
p = subprocess.run(['zstd', '-dcq'], input=data[off:], capture_output=True)
if p.stdout[:4] != b'\x7fELF':
    sys.exit('vm: decompressed kernel is not an ELF file')
open(sys.argv[2], 'wb').write(p.stdout)
PY
fi
echo "$kver"
