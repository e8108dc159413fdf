# SPDX-License-Identifier: MIT
# The GUD emulator without rasterd: vm/gudprobe.c, a libusb host written by
# hand, probes it and flushes a known frame, which the host reads back from
# the emulator's framebuffer image (dump gud-probe). vm.args= are gudemu's
# options, '+' for spaces.
. /vm/gadget.sh
modprobe virtio_blk
result "gadget: configfs gadget with a FunctionFS function" gadget_create
result "gudemu: descriptors written" gudemu_start $(echo "$args" | tr + ' ')
result "gadget: bound to dummy_udc.0, device enumerated" gadget_plug
gudprobe > /tmp/gudprobe.out 2>&1
cat /tmp/gudprobe.out
while read -r st rest; do
	case $st in
	ok) host result ok "gudprobe: ${rest#- }" >/dev/null ;;
	not) host result fail "gudprobe: ${rest#ok - }" >/dev/null ;;
	*) host result fail "gudprobe: $st $rest" >/dev/null ;;
	esac
done < /tmp/gudprobe.out
host gudfb gud-probe >/dev/null
result "gadget: unbound from the UDC, the emulator saw it" gadget_unplug
host gudfb gud-unplugged >/dev/null
gudemu_stop
