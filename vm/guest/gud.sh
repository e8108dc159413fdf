# SPDX-License-Identifier: MIT
# rasterd --backend gud on the emulated display (vm/gudemu.c over
# dummy_hcd): vm/session.c's client session on device models and specs
# (LZ4 taken, LZ4 refused by the spec, a display that offers only RGB565,
# R8 asked for by the spec), every checkpoint read back by the host from
# the emulator's framebuffer image; then, on the first, an unplug and a
# replug under a client that stays connected throughout.
. /vm/gadget.sh
export RASTERD_SOCKET=/run/rasterd/rasterd.sock
MODEL="--lz4 --status-on-set --max-buffer 262144 --formats xrgb8888,rgb565,r8 --mode 640x480
	--mode 320x240"
modprobe virtio_blk
result "gadget: configfs gadget with a FunctionFS function" gadget_create

# drawn NAME: once the emulator has stopped receiving, the host reads NAME.
drawn() {
	settled /tmp/gudemu.out '^buffer' >/dev/null
	host gudfb "$DUMP_PREFIX$1" >/dev/null
}

# replug: a client draws, the display goes and the client draws more, a
# new client is served meanwhile; back, the display shows the last frame.
replug() {
	mkfifo /tmp/client
	rasterctl run - < /tmp/client > /tmp/client.out 2>&1 &
	client=$!
	exec 6> /tmp/client
	printf 'clear 0xff336699\ncolor 0xffffcc00\nrect 100 50 200 120\npresent\nsync\n' >&6
	drawn plugged
	result "unplug: unbound from the UDC, the emulator saw it" gadget_unplug
	host gudfb "${DUMP_PREFIX}unplugged" >/dev/null
	printf 'color 0xff20c040\nrect 300 200 200 200\npresent\nsync\n' >&6
	result "unplug: a new client is served while the display is gone" timeout 10 rasterctl sync
	# Long enough for the daemon to have looked for the display and not found it.
	sleep 2
	local ons
	ons=$(grep -c 'display on' /tmp/gudemu.out)
	result "replug: bound again, device enumerated" gadget_plug
	local i=0
	while [ "$(grep -c 'display on' /tmp/gudemu.out)" = "$ons" ] && [ $i -lt 200 ]; do
		sleep 0.05
		i=$((i + 1))
	done
	result "replug: the daemon enabled the display again" \
		[ "$(grep -c 'display on' /tmp/gudemu.out)" != "$ons" ]
	# Whoever did not, the display is there for a host that looks afresh.
	result "replug: a new libusb context finds the display" gudprobe find
	drawn replugged
	exec 6>&-
	wait $client
	result "unplug: the client connected throughout exited 0" [ $? -eq 0 ]
	cat /tmp/client.out
}

# run NAME SPEC GUDEMU-ARGS...: the session on rasterd --backend SPEC.
run() {
	local name=$1 spec=$2 i=0
	shift 2
	result "$name: emulator ready" gudemu_start "$@"
	result "$name: plugged in, device enumerated" gadget_plug
	rm -f "$RASTERD_SOCKET"
	rasterd --backend "$spec" --log-level debug 2> /tmp/rasterd-$name.log &
	daemon=$!
	while [ ! -S "$RASTERD_SOCKET" ] && [ $i -lt 200 ]; do
		sleep 0.05
		i=$((i + 1))
	done
	result "$name: daemon listening" [ -S "$RASTERD_SOCKET" ]
	# The session's first picture is the daemon's first frame, sent once it
	# has enabled the display.
	i=0
	while ! grep -q 'display on' /tmp/gudemu.out && [ $i -lt 200 ]; do
		sleep 0.05
		i=$((i + 1))
	done
	settled /tmp/gudemu.out '^buffer' >/dev/null
	DUMP_PREFIX=$name- session
	result "$name: client session ran to its end" [ $? -eq 0 ]
	[ "$name" = lz4 ] && DUMP_PREFIX=$name- replug
	kill -TERM $daemon
	wait $daemon
	local status=$?
	echo "rasterd ($name) exit status $status"
	result "$name: daemon exited with status 0 on SIGTERM" [ $status -eq 0 ]
	result "$name: no error in the daemon log" sh -c "! grep -q ': error:' /tmp/rasterd-$name.log"
	cat /tmp/rasterd-$name.log
	gadget_unplug
	gudemu_stop
}

run lz4 gud $MODEL
run nolz4 gud,nolz4 $MODEL
run rgb565 gud --lz4 --formats rgb565 --mode 640x480
run r8 gud:,format=r8 $MODEL
