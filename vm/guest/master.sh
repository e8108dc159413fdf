# SPDX-License-Identifier: MIT
# DRM master: rasterd started while another process holds it must not
# touch the screen, then draw the whole frame once master is free; and
# clear refusals for displays that cannot be had.
export RASTERD_SOCKET=/run/rasterd/rasterd.sock
mkfifo /tmp/hold /tmp/client
holdmaster /dev/dri/card0 < /tmp/hold > /tmp/hold.out &
exec 5> /tmp/hold
i=0
while ! grep -q master /tmp/hold.out && [ $i -lt 100 ]; do
	sleep 0.05
	i=$((i + 1))
done
result "drm: another process holds DRM master" grep -q master /tmp/hold.out
dump held
rasterd --backend drm --log-level debug 2> /tmp/rasterd.log 5>&- &
daemon=$!
while [ ! -S "$RASTERD_SOCKET" ]; do sleep 0.05; done
rasterctl run - < /tmp/client 5>&- &
exec 6> /tmp/client
echo "clear 0xff336699" >&6
echo "color 0xffffcc00" >&6
echo "rect 100 50 200 120" >&6
echo "present" >&6
echo "sync" >&6
# The daemon has composed the frame and found the display taken.
i=0
while ! grep -q 'display not ours' /tmp/rasterd.log && [ $i -lt 200 ]; do
	sleep 0.05
	i=$((i + 1))
done
sleep 0.5
dump waiting
exec 5>&-
settled /tmp/rasterd.log 'drm backend: frame .* on screen' >/dev/null
dump regained
result "drm: the daemon waited for DRM master" grep -q 'no DRM master yet' /tmp/rasterd.log
result "drm: the daemon took DRM master once free" grep -q 'DRM master is ours' /tmp/rasterd.log
exec 6>&-
kill -TERM $daemon
wait $daemon
result "drm: daemon exited with status 0" [ $? -eq 0 ]
cat /tmp/rasterd.log

# refuses SPEC WORDS: rasterd --backend SPEC fails, saying WORDS.
refuses() {
	rasterd --backend "$1" --socket /tmp/refused.sock 2> /tmp/refused.log
	local rc=$?
	cat /tmp/refused.log
	[ $rc -ne 0 ] && grep -q "$2" /tmp/refused.log
}
result "drm: a mode the connector does not offer is refused by name" \
	refuses drm::1234x567 "mode 1234x567 not offered"
result "drm: an unknown connector is refused by name" refuses drm:HDMI-A-7 "no connector named HDMI-A-7"
result "drm: a format the plane does not offer is refused" refuses drm:,rgb565 "does not offer RGB565"
result "drm: a missing device is refused" refuses drm:/dev/dri/card9 "card9: No such file"
result "fbdev: a missing device is refused" refuses fbdev:/dev/fb9 "fb9: No such file"
result "drm: a framebuffer device is refused as not DRM" refuses drm:/dev/fb0 "is not a DRM device"
result "fbdev: a DRM device is refused as not a framebuffer" refuses fbdev:/dev/dri/card0 \
	"is not a framebuffer device"
