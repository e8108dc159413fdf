# SPDX-License-Identifier: MIT
# rasterd itself on each backend spec of vm.args= ('+'-separated): the
# client session of vm/session.c, frames on screen counted from the
# daemon's debug log, then a clean exit that gives the console back.
export RASTERD_SOCKET=/run/rasterd/rasterd.sock
for spec in $(echo "$args" | tr + ' '); do
	name=${spec%%:*}
	dump "$name-console"
	rasterd --backend "$spec" --log-level debug 2> /tmp/rasterd-$name.log &
	daemon=$!
	i=0
	while [ ! -S "$RASTERD_SOCKET" ] && [ $i -lt 200 ]; do
		sleep 0.05
		i=$((i + 1))
	done
	result "$name: daemon listening" [ -S "$RASTERD_SOCKET" ]
	DUMP_PREFIX=$name- session
	result "$name: client session ran to its end" [ $? -eq 0 ]
	# The last frames (the session's layers going away) may still wait
	# for their flip: count once none has come for half a second, as the
	# host counts the mem backend's frames once they have settled.
	frames=$(settled /tmp/rasterd-$name.log "$name backend: frame .* on screen")
	kill -TERM $daemon
	wait $daemon
	result "$name: daemon exited with status 0 on SIGTERM" [ $? -eq 0 ]
	# The host compares this with the mem backend's frame count.
	host frames "$name" "$frames" >/dev/null
	dump "$name-console-after"
	result "$name: no error in the daemon log" sh -c "! grep -q ': error:' /tmp/rasterd-$name.log"
	cat /tmp/rasterd-$name.log
done
