# SPDX-License-Identifier: MIT
# gpio-sim (built out of tree): a chip made through configfs, proved with
# libgpiod, the watcher and the kernel's trace; then rasterd's reset and
# backlight lines, its buttons and its start-up errors on it. What the
# host checks is sent to it as traces (vm/gpiocheck.py checks them).
. /vm/gpiosim.sh
export RASTERD_SOCKET=/run/rasterd/rasterd.sock
result "gpio-sim: the module loads" modprobe gpio-sim
mount -t configfs none /sys/kernel/config
result "gpio-sim: a live chip made through configfs" gpiosim_make rasterd \
	lcd-reset lcd-backlight btn-ok btn-back held probe-out probe-in spare
result "gpio-sim: sim_gpioN/value and pull under /sys/devices/platform" \
	test -f "$sim_dir/sim_gpio7/value" -a -f "$sim_dir/sim_gpio7/pull"
echo "$sim_chip $sim_dir $sim_base" > /tmp/chip
send chip /tmp/chip
gpioprobe info "$sim_chip" > /tmp/info
send info /tmp/info

# watch TAG LINE...: the watcher on lines NAME=sim_gpioN and the mem file,
# with the marks of mark() on fd 7.
watch() {
	local tag=$1 spec="" l
	shift
	for l in "$@"; do
		spec="$spec ${l%=*}=$sim_dir/sim_gpio${l#*=}/value"
	done
	rm -f /tmp/marks-$tag /tmp/gpio.mem
	mkfifo /tmp/marks-$tag
	gpiowatch -m /tmp/gpio.mem -c /tmp/marks-$tag $spec > /tmp/watch-$tag &
	watcher=$!
	exec 7> /tmp/marks-$tag
	trace_start
}

mark() {
	echo "$*" >&7
}

# says FILE WORD PID: wait until FILE has WORD while PID runs.
says() {
	while ! grep -q "$2" "$1" && kill -0 "$3" 2>/dev/null; do
		sleep 0.01
	done
}

# unwatch TAG: stop the watcher, send its record and the kernel's.
unwatch() {
	sleep 0.05
	kill -TERM $watcher
	wait $watcher
	exec 7>&-
	send "$1-watch" /tmp/watch-$1
	trace_send "$1"
}

# The harness alone: libgpiod sets an output the watcher and the trace see;
# pulls driven through sysfs come back as edge events.
watch harness out=5
gpioprobe out "$sim_chip" probe-out 1 0 1 0 > /tmp/harness-out
result "libgpiod: an output line requested and set" [ $? -eq 0 ]
unwatch harness
send harness-out /tmp/harness-out
gpioprobe edges "$sim_chip" probe-in 4 > /tmp/edges-read &
probe=$!
says /tmp/edges-read ready $probe
gpiodrive "$sim_dir/sim_gpio6/pull" up 30 down 30 up 30 down > /tmp/edges-drive
wait $probe
result "libgpiod: four edges read from pulls driven through sysfs" [ $? -eq 0 ]
send edges-read /tmp/edges-read
send edges-drive /tmp/edges-drive
# The buttons' burst below, on a line of its own: each of its edges reaches
# a reader, so that no event for it is the debounce's doing.
gpioprobe edges "$sim_chip" probe-in 6 > /tmp/burst-read &
probe=$!
says /tmp/burst-read ready $probe
gpiodrive "$sim_dir/sim_gpio6/pull" up 2 down 2 up 2 down 2 up 2 down > /tmp/burst-drive
wait $probe
result "libgpiod: the six edges of a 2 ms burst all read" [ $? -eq 0 ]
send burst-read /tmp/burst-read
send burst-drive /tmp/burst-drive

# listening PID: wait for rasterd's socket while the daemon runs.
listening() {
	local i=0
	while [ ! -S "$RASTERD_SOCKET" ] && [ $i -lt 200 ] && kill -0 "$1" 2>/dev/null; do
		sleep 0.05
		i=$((i + 1))
	done
	[ -S "$RASTERD_SOCKET" ]
}

frame() {
	printf 'clear 0xff336699\ncolor 0xffffcc00\nrect 4 4 20 10\npresent\nsync\n' | rasterctl run -
}

# panel TAG FLAG SPEC: rasterd --backend SPEC with reset and backlight
# (FLAG "" or ":active-low"; the lines' pulls at their inactive level):
# first frame, BLANK, UNBLANK, a frame, SIGTERM, each step marked.
panel() {
	local tag=$1 flag=$2 pull=pull-down daemon rc
	[ -n "$flag" ] && pull=pull-up
	echo $pull > "$sim_dir/sim_gpio0/pull"
	echo $pull > "$sim_dir/sim_gpio1/pull"
	rm -f "$RASTERD_SOCKET"
	watch "$tag" reset=0 backlight=1
	mark start
	rasterd --backend "$3" --log-level debug \
		--gpio-reset "$sim_chip:lcd-reset$flag" \
		--gpio-backlight "$sim_chip:lcd-backlight$flag" 2> /tmp/rasterd-$tag.log &
	daemon=$!
	result "$tag: daemon listening" listening $daemon
	sleep 0.3
	mark present
	result "$tag: a frame presented" frame
	sleep 0.2
	mark blank
	result "$tag: rasterctl blank" rasterctl blank
	mark blanked
	sleep 0.2
	mark unblank
	result "$tag: rasterctl unblank" rasterctl unblank
	mark unblanked
	sleep 0.3
	mark present2
	result "$tag: a frame presented after UNBLANK" frame
	sleep 0.2
	mark term
	kill -TERM $daemon
	wait $daemon
	rc=$?
	mark exited
	result "$tag: daemon exited with status 0 on SIGTERM" [ $rc -eq 0 ]
	result "$tag: no error in the daemon log" sh -c "! grep -q ': error:' /tmp/rasterd-$tag.log"
	cat /tmp/rasterd-$tag.log
	unwatch "$tag"
}
panel panel "" mem:64x48,file=/tmp/gpio.mem
panel panel-low ":active-low" mem:64x48,file=/tmp/gpio.mem
# On virtio-gpu, the screen's side is the kernel's own record of the page
# flips it completed (drm_vblank_event_delivered).
panel panel-drm "" drm

# Buttons: ok active-high (pressed when pulled up), back active-low.
echo pull-down > "$sim_dir/sim_gpio2/pull"
echo pull-up > "$sim_dir/sim_gpio3/pull"
rm -f "$RASTERD_SOCKET"
rasterd --backend mem:64x48,file=/tmp/gpio.mem --log-level debug --debounce-ms 60 \
	--gpio-button "ok=$sim_chip:btn-ok" --gpio-button "back=$sim_chip:3:active-low" \
	2> /tmp/rasterd-buttons.log &
daemon=$!
result "buttons: daemon listening" listening $daemon
rasterctl events > /tmp/events 2> /tmp/events.err &
events=$!
# Subscribed once a BLANK asked after it started comes back as POWER.
i=0
while ! grep -q 'power blanked=1' /tmp/events && [ $i -lt 50 ]; do
	rasterctl blank unblank
	sleep 0.1
	i=$((i + 1))
done
result "buttons: rasterctl events subscribed (a BLANK came back as POWER)" \
	grep -q 'power blanked=1' /tmp/events
gpiodrive "$sim_dir/sim_gpio2/pull" up 2 down 2 up 2 down 2 up 2 down > /tmp/drive-burst
sleep 0.2
gpiodrive "$sim_dir/sim_gpio2/pull" up 200 down > /tmp/drive-clean
sleep 0.2
gpiodrive "$sim_dir/sim_gpio2/pull" up 3 down 3 up 200 down 3 up 3 down > /tmp/drive-bouncy
sleep 0.2
gpiodrive "$sim_dir/sim_gpio3/pull" down 200 up > /tmp/drive-back
sleep 0.3
kill -INT $events
wait $events
cat /tmp/events.err
for f in burst clean bouncy back; do
	send "drive-$f" /tmp/drive-$f
done
send events /tmp/events
kill -TERM $daemon
wait $daemon
result "buttons: daemon exited with status 0 on SIGTERM" [ $? -eq 0 ]
cat /tmp/rasterd-buttons.log

# Idle timeout: no frame for a second blanks (backlight off, POWER idle);
# a press wakes the display (POWER wake, backlight on with the next frame).
echo pull-down > "$sim_dir/sim_gpio1/pull"
rm -f "$RASTERD_SOCKET"
watch idle backlight=1
rasterd --backend mem:64x48,file=/tmp/gpio.mem --log-level debug --idle-timeout 1 \
	--gpio-backlight "$sim_chip:lcd-backlight" --gpio-button "ok=$sim_chip:btn-ok" \
	2> /tmp/rasterd-idle.log &
daemon=$!
result "idle: daemon listening" listening $daemon
rasterctl events > /tmp/idle-events &
events=$!
i=0
while ! grep -q 'power blanked=1' /tmp/idle-events && [ $i -lt 50 ]; do
	rasterctl blank unblank
	sleep 0.1
	i=$((i + 1))
done
result "idle: a frame presented" frame
sleep 1.6
mark press
gpiodrive "$sim_dir/sim_gpio2/pull" up 100 down > /tmp/idle-drive
sleep 0.4
kill -INT $events
wait $events
kill -TERM $daemon
wait $daemon
result "idle: daemon exited with status 0 on SIGTERM" [ $? -eq 0 ]
cat /tmp/rasterd-idle.log
unwatch idle
send idle-events /tmp/idle-events
send idle-drive /tmp/idle-drive

# refused "WORD..." ARGS...: rasterd with ARGS exits non-zero, its message
# naming every WORD.
refused() {
	local words=$1 rc w
	shift
	rasterd --backend mem:64x48 --mem-file /tmp/refused.mem --socket /tmp/refused.sock \
		"$@" 2> /tmp/refused.log
	rc=$?
	cat /tmp/refused.log
	[ $rc -ne 0 ] || return 1
	for w in $words; do
		grep -q -- "$w" /tmp/refused.log || return 1
	done
}
mkfifo /tmp/hold
gpioprobe hold "$sim_chip" held < /tmp/hold > /tmp/hold.out &
holder=$!
exec 8> /tmp/hold
says /tmp/hold.out held $holder
result "errors: a line held by another consumer is refused, naming the line and its holder" \
	refused "$sim_chip held gpioprobe" --gpio-backlight "$sim_chip:held"
exec 8>&-
result "errors: a missing chip is refused by name" refused gpiochip9 --gpio-reset gpiochip9:0
result "errors: a missing line name is refused by name" \
	refused "$sim_chip nosuchline" --gpio-button "ok=$sim_chip:nosuchline"
result "errors: a line number past the chip's end is refused by name" \
	refused "$sim_chip 8" --gpio-backlight "$sim_chip:8"
result "errors: one line given to two buttons is refused by name (the kernel's busy)" \
	refused "$sim_chip btn-ok rasterd" \
	--gpio-button "a=$sim_chip:2" --gpio-button "b=$sim_chip:btn-ok"
result "errors: the backlight on the reset's line is refused by name" \
	refused "$sim_chip lcd-reset rasterd" \
	--gpio-reset "$sim_chip:0" --gpio-backlight "$sim_chip:lcd-reset"
