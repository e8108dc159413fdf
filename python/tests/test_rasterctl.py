# SPDX-License-Identifier: MIT
"""The same scene drawn by rasterctl (its command line, its own use of
librasterd) and through the binding gives the same pixels."""
import os
import subprocess

import support
from support import pixels, show

SCENE = """
clear 0xff202020
color 0xffffa000
stroke 3 round round
polyline 5 5 40 30 60 8
color 0xff3366cc
fill-rule even-odd
polygon 10 10 50 12 30 40 | 20 18 36 20 30 30
aa grid4
color 0x80ffffff
rect 2.5 30.25 20 10.5
aa exact
blend add
color 0xff400000
segments 0 47 63 0 0 0 63 47
blend src-over
triangle 40 30 0xffff0000 60 30 0xff00ff00 50 46 0xff0000ff
stroke 1
line 0.5 0.5 63.5 20.25
font 1 --match "DejaVu Sans"
color 0xffffffff
text 2 44 Hi size=12 font=1
"""


def python_scene(c):
    c.clear(0xFF202020)
    c.set_color(0xFFFFA000)
    c.set_stroke(3, "round", "round")
    c.polyline([(5, 5), (40, 30), (60, 8)])
    c.set_color(0xFF3366CC)
    c.set_fill_rule("even-odd")
    c.polygon([(10, 10), (50, 12), (30, 40)], [(20, 18), (36, 20), (30, 30)])
    c.set_aa("grid4")
    c.set_color((255, 255, 255, 0x80))
    c.rect(2.5, 30.25, 20, 10.5)
    c.set_aa("exact")
    c.set_blend("add")
    c.set_color(0xFF400000)
    c.segments([((0, 47), (63, 0)), ((0, 0), (63, 47))])
    c.set_blend("src-over")
    c.triangle((40, 30), (60, 30), (50, 46), colors=(0xFFFF0000, 0xFF00FF00, 0xFF0000FF))
    c.set_stroke(1)
    c.line(0.5, 0.5, 63.5, 20.25)
    c.font_match(1, "DejaVu Sans")
    c.set_color(0xFFFFFFFF)
    c.text(2, 44, "Hi", font=1, size=12)


def test_rasterctl_and_python_draw_the_same_pixels(daemon, conn, tmp_path):
    scene = tmp_path / "scene.txt"
    scene.write_text(SCENE)
    png = tmp_path / "ctl.png"
    out = subprocess.run([support.RASTERCTL, "--socket", daemon.socket, "run", str(scene),
                          "snapshot", str(png)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    w, h, ctl = support.read_png(str(png))
    assert (w, h) == (conn.info.width, conn.info.height)
    python_scene(conn)
    show(conn)
    py = pixels(conn.snapshot())
    assert len(set(py)) > 20             # a scene, not a blank screen
    assert py == ctl
    os.unlink(png)
