#!/bin/sh
# SPDX-License-Identifier: MIT
# make demo: run rasterd on a memory framebuffer in a temporary directory,
# draw the demo scene, save the composed display as demo.png, stop rasterd.
# Usage: examples/demo.sh BUILD_DIR
set -eu
b=${1:-build}
dir=$(mktemp -d "${TMPDIR:-/tmp}/rasterd-demo.XXXXXX")
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$dir"' EXIT INT TERM
"$b/rasterd" --backend mem:800x640 --mem-file "$dir/fb" --socket "$dir/sock" \
	--log-level warn &
pid=$!
i=0
while [ ! -S "$dir/sock" ]; do
	i=$((i + 1))
	[ "$i" -le 200 ] || { echo "demo: rasterd did not start" >&2; exit 1; }
	sleep 0.05
done
RASTERD_SOCKET="$dir/sock" "$b/examples/demo" --logo examples/logo.png -- "$b/rasterctl" snapshot demo.png
kill -TERM "$pid"
wait "$pid"
echo "demo: wrote demo.png"
