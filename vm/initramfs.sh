#!/bin/sh
# SPDX-License-Identifier: MIT
# Build the guest's gzip cpio: busybox, the display drivers with their
# dependencies, the given programs with every library ldd names, vm/init and
# the guest scripts under /vm, out-of-tree modules (*.ko) under extra/.
# usage: vm/initramfs.sh OUT.cpio.gz KVER PROGRAM|SCRIPT.sh|MODULE.ko...
set -eu
out=$1
kver=$2
shift 2
src=$(dirname "$0")
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT

mkdir -p "$root/bin" "$root/dev" "$root/proc" "$root/sys" "$root/tmp" "$root/run" "$root/vm"
cp /bin/busybox "$root/bin/busybox"
install -m 755 "$src/init" "$root/init"
cp "$src"/guest/* "$root/vm/"

# What the out-of-tree modules depend on, by module name.
ko_depends() {
	for p in "$@"; do
		case $p in *.ko) modinfo -F depends "$p" | tr , '\n' ;; esac
	done
}

# Driver modules and their dependency chains, at their usual paths: the
# displays; the USB gadget stack (a GUD display served through FunctionFS
# over dummy_hcd) and the disk its framebuffer file is on; what the
# out-of-tree modules need.
for m in virtio_gpu cirrus bochs dummy_hcd libcomposite usb_f_fs virtio_blk $(ko_depends "$@"); do
	modprobe -S "$kver" --show-depends "$m" | awk '$1 == "insmod" {print $2}'
done | sort -u | while read -r ko; do
	mkdir -p "$root$(dirname "$ko")"
	cp "$ko" "$root$ko"
	# Uncompressed modules load without the kernel's failed first attempt.
	case $ko in *.xz) xz -d "$root$ko" ;; esac
done
cp "/lib/modules/$kver/modules.order" "/lib/modules/$kver/modules.builtin" \
   "/lib/modules/$kver/modules.builtin.modinfo" "$root/lib/modules/$kver/"
for p in "$@"; do
	case $p in *.ko) mkdir -p "$root/lib/modules/$kver/extra" && cp "$p" "$root/lib/modules/$kver/extra/" ;; esac
done
depmod -b "$root" "$kver"

# Programs keep their names under /bin, libraries their paths; scripts
# (*.sh) join the guest scripts in /vm.
for p in "$@"; do
	case $p in
	*.sh) cp "$p" "$root/vm/"; continue ;;
	*.ko) continue ;;
	esac
	cp "$p" "$root/bin/"
	ldd "$p" 2>/dev/null | grep -o '/[^ ]*' | while read -r lib; do
		mkdir -p "$root$(dirname "$lib")"
		cp -L "$lib" "$root$lib"
	done
done

(cd "$root" && find . | cpio -o -H newc --quiet) | gzip -1 > "$out"
