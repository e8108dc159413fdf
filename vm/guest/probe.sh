# SPDX-License-Identifier: MIT
# Proves the harness itself: a known pattern written straight into /dev/fb0
# must come back from the host's screendump.
echo 0 > /sys/class/vtconsole/vtcon1/bind
result probe-fb probe /dev/fb0
dump probe-fb
