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

# The USB display: the emulator, the hand-written host and rasterd's gud
# backend with the session, each under memcheck. The emulator is stopped by
# a signal with its bulk thread running: its verdict is memcheck's summary,
# definite leaks counted (the thread's stack is only possibly lost).
. /vm/gadget.sh
gadget_create
GUDEMU_WRAP="/usr/bin/valgrind --leak-check=full --errors-for-leak-kinds=definite" \
	GUDFB=/tmp/gudfb gudemu_start --lz4 --status-on-set --max-buffer 262144
gadget_plug
result "valgrind: gudprobe, no errors, no leaks" $vg gudprobe
rm -f "$RASTERD_SOCKET"
$vg rasterd --backend gud 2> /tmp/vg-gud.log &
daemon=$!
while ! grep -q "gud backend:" /tmp/vg-gud.log; do sleep 0.2; done
DUMP_PREFIX=gud- session
result "valgrind: the session on rasterd gud ran to its end" [ $? -eq 0 ]
# Unplugged and back: the daemon finds the display again and draws on it.
ons=$(grep -c 'display on' /tmp/gudemu.out)
gadget_unplug
rasterctl clear 0xff102030 present sync
sleep 1.5
gadget_plug
i=0
while [ "$(grep -c 'display on' /tmp/gudemu.out)" = "$ons" ] && [ $i -lt 400 ]; do
	sleep 0.05
	i=$((i + 1))
done
result "valgrind: rasterd gud found the display again" \
	[ "$(grep -c 'display on' /tmp/gudemu.out)" != "$ons" ]
result "valgrind: rasterd gud draws after the replug" timeout 60 rasterctl clear 0xff405060 present sync
kill -TERM $daemon
wait $daemon
result "valgrind: rasterd gud, no errors, no leaks" [ $? -eq 0 ]
cat /tmp/vg-gud.log
gadget_unplug
gudemu_stop
result "valgrind: gudemu, no errors, no definite leaks" grep -q "ERROR SUMMARY: 0 errors" /tmp/gudemu.log
