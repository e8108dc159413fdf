# SPDX-License-Identifier: MIT
# Each backend driven directly (vm/present.c) on the device of this boot;
# vm.args= names the backend specs, separated by '+'. The console stays
# bound, so the dump after each run shows whether it came back.
for spec in $(echo "$args" | tr + ' '); do
	dump "$spec-before"
	result "$spec: frames presented in order, each on screen" present "$spec"
	dump "$spec-after"
done
