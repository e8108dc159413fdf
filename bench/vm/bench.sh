# SPDX-License-Identifier: MIT
# The VM bench in the guest: vmbench against rasterd on each backend spec
# of vm.args= ('+'-separated); each result line goes to the host together
# with the median bytes the backend wrote to scanout per frame (its log).
export RASTERD_SOCKET=/run/rasterd/rasterd.sock
for spec in $(echo "$args" | tr + ' '); do
	name=${spec%%:*}
	for mode in full damage; do
		rm -f "$RASTERD_SOCKET"
		rasterd --backend "$spec" --log-level debug 2> /tmp/bench.log &
		daemon=$!
		while [ ! -S "$RASTERD_SOCKET" ]; do sleep 0.05; done
		[ $mode = full ] && frames=40 || frames=200
		line=$(vmbench $mode $frames)
		result "bench: vmbench $mode on $spec" [ -n "$line" ]
		kill -TERM $daemon
		wait $daemon
		# The median: the first frame into a never written buffer is whole.
		bytes=$(grep -o '[0-9]* bytes written' /tmp/bench.log | tail -n $frames |
			sort -n | awk '{ v[NR] = $1 } END { if (NR) print v[int((NR + 1) / 2)] }')
		host bench "$name $spec $line bytes_per_frame $bytes" >/dev/null
	done
done
