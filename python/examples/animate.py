#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A star turning at the display's rate: draw a frame, present it, wait
until it is on the screen, draw the next. The angle follows the time the
last frame reached the screen, so the star turns at one speed whatever
the display's rate.

    python3 animate.py [--socket PATH] [--frames N]
"""
import argparse
import math
import sys

import rasterd


def star(cx, cy, outer, inner, angle, tips=5):
    return [(cx + (outer if i % 2 == 0 else inner) * math.cos(angle + i * math.pi / tips),
             cy + (outer if i % 2 == 0 else inner) * math.sin(angle + i * math.pi / tips))
            for i in range(2 * tips)]


def main():
    p = argparse.ArgumentParser(description="a star turning at the display's rate")
    p.add_argument("--socket", help="the daemon's socket (default $RASTERD_SOCKET or the library's)")
    p.add_argument("--frames", type=int, default=0, help="stop after N frames (default: never)")
    args = p.parse_args()
    if args.frames < 0:
        p.error("--frames must be >= 0")

    with rasterd.Connection(args.socket) as c:
        w, h = c.info.width, c.info.height
        cx, cy, r = w / 2, h / 2, min(w, h) * 0.45
        c.set_stroke(max(1.0, r / 40), "round", "round")
        frame, start, now = 0, None, 0
        try:
            while args.frames == 0 or frame < args.frames:
                t = 0.0 if start is None else (now - start) / 1e9
                angle = t * math.pi / 4                   # an eighth of a turn a second
                pts = star(cx, cy, r, r * 0.4, angle - math.pi / 2)
                c.clear(0xFF101820)
                c.set_color((255, 200, 40))
                c.polygon(pts)
                c.set_color((255, 255, 255, 160))
                c.polyline(pts, closed=True)
                frame = c.present()
                c.wait_presented(frame, timeout=5)
                shown, now = c.presented()
                start = now if start is None else start
            c.sync()
        except KeyboardInterrupt:
            pass
        secs = (now - start) / 1e9 if start is not None else 0.0
        rate = f", {(frame - 1) / secs:.1f} Hz" if secs > 0 else ""
        print(f"animate: {frame} frames{rate}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
