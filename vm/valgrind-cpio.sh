#!/bin/sh
# SPDX-License-Identifier: MIT
# A cpio to append to the guest's initramfs (the kernel unpacks both):
# valgrind's memcheck and the dynamic loader's debug symbols, which
# memcheck needs to redirect strlen in ld.so.
# usage: vm/valgrind-cpio.sh OUT.cpio.gz
set -eu
out=$1
need=""
[ -x /usr/bin/valgrind.bin ] || need="$need valgrind"
dpkg-query -W -f='${Status}' libc6-dbg 2>/dev/null | grep -q 'install ok installed' ||
	need="$need libc6-dbg"
command -v readelf >/dev/null || need="$need binutils"
if [ -n "$need" ]; then
	echo "vm: installing$need" >&2
	DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $need >&2
fi
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
vgdir=/usr/libexec/valgrind
mkdir -p "$root/usr/bin" "$root$vgdir"
cp /usr/bin/valgrind /usr/bin/valgrind.bin "$root/usr/bin/"
cp $vgdir/memcheck-amd64-linux $vgdir/vgpreload_core-amd64-linux.so \
   $vgdir/vgpreload_memcheck-amd64-linux.so $vgdir/default.supp "$root$vgdir/"
id=$(readelf -n /lib64/ld-linux-x86-64.so.2 | awk '/Build ID/ { print $3 }')
dbg=/usr/lib/debug/.build-id/$(echo "$id" | cut -c1-2)/$(echo "$id" | cut -c3-).debug
if [ ! -f "$dbg" ]; then
	echo "vm: no debug symbols for ld.so ($dbg); valgrind cannot run" >&2
	exit 1
fi
mkdir -p "$root$(dirname "$dbg")"
cp "$dbg" "$root$dbg"
(cd "$root" && find . | cpio -o -H newc --quiet) | gzip -1 > "$out"
