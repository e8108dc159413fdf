#!/bin/sh
# SPDX-License-Identifier: MIT
# Build the gpio-sim driver as an out-of-tree module for the guest kernel
# KVER: Debian builds neither gpio-sim nor the irq_sim it needs, so both
# come from Debian's linux-source-6.12 and are linked into one module,
# against linux-headers-KVER. irq_sim's one call to irq_to_desc(), which
# the kernel does not export, becomes generic_handle_irq(), which runs the
# same handle_simple_irq() that irq_sim gives each of its interrupts.
# The module is kept in OUTDIR/gpio-sim-KVER/ and built only once. Prints
# its path on stdout.
# usage: vm/gpio-sim.sh OUTDIR KVER
set -eu
out=$1
kver=$2
dir=$out/gpio-sim-$kver
ko=$dir/gpio-sim.ko
if [ -s "$ko" ]; then
	echo "$ko"
	exit 0
fi

tarball=/usr/src/linux-source-6.12.tar.xz
need=""
[ -f "$tarball" ] || need="$need linux-source-6.12"
[ -d "/lib/modules/$kver/build" ] || need="$need linux-headers-$kver"
if [ -n "$need" ]; then
	echo "vm: installing$need" >&2
	DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $need >&2
fi

start=$(date +%s)
rm -rf "$dir.tmp"
mkdir -p "$dir.tmp"
# --occurrence: stop reading the 150 MB archive once both files are out.
tar -xJf "$tarball" -C "$dir.tmp" --strip-components=3 --occurrence \
	linux-source-6.12/drivers/gpio/gpio-sim.c linux-source-6.12/kernel/irq/irq_sim.c
# A composite module cannot share its name with one of its sources.
mv "$dir.tmp/gpio-sim.c" "$dir.tmp/gpio-sim-main.c"
sed -i 's/handle_simple_irq(irq_to_desc(irqnum));/generic_handle_irq(irqnum);/' \
	"$dir.tmp/irq_sim.c"
if grep -q irq_to_desc "$dir.tmp/irq_sim.c"; then
	echo "vm: irq_sim.c still calls irq_to_desc() after patching" >&2
	exit 1
fi
printf 'obj-m := gpio-sim.o\ngpio-sim-y := gpio-sim-main.o irq_sim.o\n' > "$dir.tmp/Kbuild"
# Not the variables of the make that runs this (CC=clang, sanitizer
# LDFLAGS): the module is built as the kernel was.
env -u MAKEFLAGS -u MAKELEVEL -u MFLAGS \
	make -s -j2 -C "/lib/modules/$kver/build" M="$(cd "$dir.tmp" && pwd)" modules >&2
rm -rf "$dir"
mv "$dir.tmp" "$dir"
echo "vm: gpio-sim built in $(($(date +%s) - start)) s" >&2
echo "$ko"
