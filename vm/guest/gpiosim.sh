# SPDX-License-Identifier: MIT
# gpio-sim helpers for the guest scripts: the chip made through configfs,
# the kernel's gpio_value trace, results sent to the host.

# gpiosim_make NAME LINENAME...: a live chip of one bank, a line per name;
# sets sim_chip (gpiochipN), sim_dir (its sim_gpioN/ files) and sim_base
# (its first global GPIO number, as the kernel's trace names lines).
gpiosim_make() {
	local cfg=/sys/kernel/config/gpio-sim/$1 i=0 c
	shift
	mkdir "$cfg" "$cfg/bank0" || return 1
	echo $# > "$cfg/bank0/num_lines"
	for n in "$@"; do
		mkdir "$cfg/bank0/line$i"
		echo "$n" > "$cfg/bank0/line$i/name"
		i=$((i + 1))
	done
	echo 1 > "$cfg/live" || return 1
	sim_chip=$(cat "$cfg/bank0/chip_name")
	sim_dir=/sys/devices/platform/$(cat "$cfg/dev_name")/$sim_chip
	# The sysfs class device's parent is the platform device of the chip's
	# only bank.
	for c in /sys/class/gpio/gpiochip*; do
		[ "$(readlink -f "$c/device")" = "$(readlink -f "$sim_dir/..")" ] &&
			sim_base=$(cat "$c/base")
	done
	[ -c "/dev/$sim_chip" ] && [ -n "$sim_base" ]
}

# trace_start: the kernel records every GPIO output value set and every
# DRM page flip event it delivers from now on, stamped with CLOCK_MONOTONIC
# ("mono"), like the watcher's samples.
trace_start() {
	local t=/sys/kernel/tracing
	[ -d $t/events ] || mount -t tracefs none $t
	echo mono > $t/trace_clock
	echo 1 > $t/events/gpio/gpio_value/enable
	echo 1 > $t/events/drm/drm_vblank_event_delivered/enable
	echo > $t/trace
}

# send NAME FILE: FILE to the host, a "trace NAME ..." command per line.
send() {
	local line
	while read -r line; do
		host trace "$1" $line >/dev/null
	done < "$2"
}

# trace_send NAME: the recorded events to the host.
trace_send() {
	grep -E 'gpio_value:|drm_vblank_event_delivered:' /sys/kernel/tracing/trace > /tmp/trace-$1
	send "$1-trace" /tmp/trace-$1
}
