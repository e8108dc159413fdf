# SPDX-License-Identifier: MIT
# The USB gadget of a GUD display (sourced): dummy_hcd gives the guest a
# USB device controller wired to a host controller of its own; configfs
# makes a gadget 1d50:614d with one FunctionFS function, which vm/gudemu.c
# serves. Unplug is unbinding the gadget from the UDC, replug binding it.
GADGET=/sys/kernel/config/usb_gadget/gud
FFS=/dev/ffs-gud

# gadget_create: the modules, configfs and the gadget, not yet bound.
gadget_create() {
	modprobe dummy_hcd && modprobe libcomposite && modprobe usb_f_fs || return 1
	mount -t configfs none /sys/kernel/config || return 1
	mkdir -p $GADGET/strings/0x409 $GADGET/configs/c.1/strings/0x409 $GADGET/functions/ffs.gud
	echo 0x1d50 > $GADGET/idVendor
	echo 0x614d > $GADGET/idProduct
	echo rasterd > $GADGET/strings/0x409/manufacturer
	echo "GUD emulator" > $GADGET/strings/0x409/product
	echo 0001 > $GADGET/strings/0x409/serialnumber
	echo gud > $GADGET/configs/c.1/strings/0x409/configuration
	ln -s $GADGET/functions/ffs.gud $GADGET/configs/c.1/
	mkdir -p $FFS
	mount -t functionfs gud $FFS
}

# gudemu_start ARGS...: the emulator on the gadget's FunctionFS, writing
# $GUDFB (default /dev/vda, the host's framebuffer image), run under
# $GUDEMU_WRAP when set; returns once its descriptors are written. Its pid
# is in $gudemu. Right after the last emulator closed it, the function may
# still be closing (FunctionFS resets it from a work item): an emulator
# that gives up or hangs then is stopped and started again, up to 5 times.
gudemu_start() {
	local i try
	for try in 1 2 3 4 5; do
		$GUDEMU_WRAP gudemu "$@" $FFS "${GUDFB:-/dev/vda}" > /tmp/gudemu.out 2> /tmp/gudemu.log &
		gudemu=$!
		i=0
		while ! grep -q ready /tmp/gudemu.out && kill -0 $gudemu 2>/dev/null &&
			[ $i -lt 200 ]; do
			sleep 0.05
			i=$((i + 1))
		done
		grep -q ready /tmp/gudemu.out && return 0
		echo "gudemu start $try failed: $(cat /tmp/gudemu.log)"
		kill $gudemu 2>/dev/null
		wait $gudemu 2>/dev/null
		sleep 0.5
	done
	return 1
}

# gudemu_stop: the emulator gone (unplug first), the function free again.
gudemu_stop() {
	kill $gudemu
	wait $gudemu 2>/dev/null
	cat /tmp/gudemu.out /tmp/gudemu.log
}

# gadget_plug / gadget_unplug: bind to / unbind from dummy_udc.0; plug waits
# until the guest's USB host has enumerated the device.
gadget_plug() {
	echo dummy_udc.0 > $GADGET/UDC || return 1
	local i=0
	while ! grep -qs 614d /sys/bus/usb/devices/*/idProduct && [ $i -lt 100 ]; do
		sleep 0.05
		i=$((i + 1))
	done
	grep -qs 614d /sys/bus/usb/devices/*/idProduct
}

# gadget_unplug: unbound, and the emulator has seen it go.
gadget_unplug() {
	local before i=0
	before=$(grep -c disabled /tmp/gudemu.out)
	echo "" > $GADGET/UDC
	while [ "$(grep -c disabled /tmp/gudemu.out)" = "$before" ] && [ $i -lt 100 ]; do
		sleep 0.05
		i=$((i + 1))
	done
	[ "$(grep -c disabled /tmp/gudemu.out)" != "$before" ]
}
