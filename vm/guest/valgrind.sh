# SPDX-License-Identifier: MIT
# Memcheck in the guest (make check-vm-valgrind): each backend of vm.args=
# driven directly, then rasterd with the client session, both under
# valgrind with leak checking; any error makes the run exit 9.
export RASTERD_SOCKET=/run/rasterd/rasterd.sock
vg="/usr/bin/valgrind -q --error-exitcode=9 --leak-check=full"
for spec in $(echo "$args" | tr + ' '); do
	result "valgrind: present $spec, no errors, no leaks" $vg present "$spec"
	rm -f "$RASTERD_SOCKET"
	$vg rasterd --backend "$spec" 2> /tmp/vg-$spec.log &
	daemon=$!
	# Wait for the backend too: the daemon listens before it opens it.
	while ! grep -q "$spec backend:" /tmp/vg-$spec.log; do sleep 0.2; done
	DUMP_PREFIX=$spec- session
	result "valgrind: the session on rasterd $spec ran to its end" [ $? -eq 0 ]
	kill -TERM $daemon
	wait $daemon
	result "valgrind: rasterd $spec, no errors, no leaks" [ $? -eq 0 ]
	cat /tmp/vg-$spec.log
done
