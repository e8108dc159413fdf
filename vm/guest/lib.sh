# SPDX-License-Identifier: MIT
# Guest helpers. The host listens on fd 3 (ttyS1) for one command per line
# and answers each with one line.

# host CMD ARGS: send a command, print the host's answer.
host() {
	echo "$*" >&3
	local answer
	read -r answer <&3
	echo "$answer"
}

# dump NAME: the host saves what the display scans out as NAME.ppm.
dump() {
	host dump "$1" >/dev/null
}

# result NAME CMD...: run CMD, report "ok"/"not ok" for NAME to the host.
result() {
	local what=$1
	shift
	if "$@"; then
		host result ok "$what" >/dev/null
	else
		host result fail "$what" >/dev/null
	fi
}

# settled LOG PATTERN: wait until lines matching PATTERN in LOG have stopped
# coming for half a second (10 s at most); print how many there are.
settled() {
	local count=-1 now i=0
	while [ $i -lt 20 ]; do
		now=$(grep -c "$2" "$1")
		[ "$now" = "$count" ] && [ "$now" -gt 0 ] && break
		count=$now
		sleep 0.5
		i=$((i + 1))
	done
	echo "$now"
}
