# SPDX-License-Identifier: MIT
# The VM bench on the emulated USB display (make bench-vm): vmbench against
# rasterd --backend gud, LZ4 taken, refused, and in RGB565; bytes a frame
# are the bulk bytes the emulator received (its "buffer" lines).
. /vm/gadget.sh
export RASTERD_SOCKET=/run/rasterd/rasterd.sock
modprobe virtio_blk
gadget_create
gudemu_start --lz4 --formats xrgb8888,rgb565 --mode 640x480
result "bench: the emulated display plugged in" gadget_plug
for run in lz4:gud raw:gud:,nolz4 565:gud:,format=rgb565; do
	name=gud-${run%%:*}
	spec=${run#*:}
	for mode in full damage; do
		rm -f "$RASTERD_SOCKET"
		ons=$(grep -c 'display on' /tmp/gudemu.out)
		rasterd --backend "$spec" 2> /tmp/bench.log &
		daemon=$!
		while [ ! -S "$RASTERD_SOCKET" ] ||
			[ "$(grep -c 'display on' /tmp/gudemu.out)" = "$ons" ]; do
			sleep 0.05
		done
		settled /tmp/gudemu.out '^buffer' >/dev/null
		from=$(wc -l < /tmp/gudemu.out)
		[ $mode = full ] && frames=40 || frames=200
		line=$(vmbench $mode $frames)
		result "bench: vmbench $mode on $spec" [ -n "$line" ]
		settled /tmp/gudemu.out '^buffer' >/dev/null
		bytes=$(tail -n +$((from + 1)) /tmp/gudemu.out |
			awk -v n=$frames '$1 == "buffer" { s += $4 } END { print int(s / n) }')
		kill -TERM $daemon
		wait $daemon
		host bench "$name $spec $line bytes_per_frame $bytes" >/dev/null
	done
done
gadget_unplug
gudemu_stop
