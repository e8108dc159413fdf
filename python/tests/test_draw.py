# SPDX-License-Identifier: MIT
"""Drawing through the binding, read back by snapshot and compared with
an independent computation or with another way to the same pixels."""
import array
import fcntl
import math
import os
import random

import pytest

import rasterd
from rasterd import Vertex
from support import H, W, pixels, rect_coverage, show

BLACK = 0xFF000000


def channel(p, shift):
    return p >> shift & 0xFF


def test_clear_fills_every_pixel(conn):
    conn.clear(0xFF123456)
    show(conn)
    assert pixels(conn.snapshot()) == [0xFF123456] * (W * H)


def test_colour_tuples_are_the_ints(conn):
    conn.clear((0x12, 0x34, 0x56))
    conn.set_clip(0, 0, 8, 8)
    conn.clear((0x65, 0x43, 0x21, 0xFF))
    show(conn)
    p = pixels(conn.snapshot())
    assert p[0] == 0xFF654321 and p[W * H - 1] == 0xFF123456


def test_rect_has_exact_area_coverage(conn):
    x, y, w, h = 10.25, 5.5, 20.5, 10.75
    conn.clear(BLACK)
    conn.set_color(0xFFFFFFFF)
    conn.rect(x, y, w, h)
    show(conn)
    p = pixels(conn.snapshot())
    worst = 0.0
    for py in range(H):
        for px in range(W):
            want = 255 * rect_coverage(x, y, w, h, px, py)
            for shift in (0, 8, 16):
                worst = max(worst, abs(channel(p[py * W + px], shift) - want))
    assert worst <= 1.0


def test_clip_limits_drawing(conn):
    conn.clear(BLACK)
    conn.set_clip(5, 6, 7, 8)
    conn.set_color(0xFF00FF00)
    conn.rect(0, 0, W, H)
    conn.reset_clip()
    conn.set_color(0xFF0000FF)
    conn.rect(40, 40, 2, 2)
    show(conn)
    p = pixels(conn.snapshot())
    for py in range(H):
        for px in range(W):
            inside = 5 <= px < 12 and 6 <= py < 14
            blue = 40 <= px < 42 and 40 <= py < 42
            assert p[py * W + px] == (0xFF00FF00 if inside else 0xFF0000FF if blue else BLACK)


def test_polygon_hole_follows_the_fill_rule(conn):
    outer = [(4, 4), (36, 4), (36, 36), (4, 36)]
    inner = [(12, 12), (28, 12), (28, 28), (12, 28)]      # same winding: nonzero fills it
    conn.clear(BLACK)
    conn.set_color(0xFFFFFFFF)
    conn.polygon(outer, inner)
    show(conn)
    nonzero = pixels(conn.snapshot())
    conn.clear(BLACK)
    conn.set_fill_rule("even-odd")
    conn.polygon(outer, inner)
    show(conn)
    evenodd = pixels(conn.snapshot())
    for py in range(H):
        for px in range(W):
            in_outer = 4 <= px < 36 and 4 <= py < 36
            in_inner = 12 <= px < 28 and 12 <= py < 28
            assert nonzero[py * W + px] == (0xFFFFFFFF if in_outer else BLACK)
            assert evenodd[py * W + px] == (0xFFFFFFFF if in_outer and not in_inner else BLACK)


def test_mesh_and_polygons_draw_what_rect_draws(conn):
    """Two triangles sharing a diagonal, as a mesh, as a polygons batch and
    as one rectangle: the mesh leaves no seam, so all three are equal."""
    quad = [(3.3, 2.7), (41.6, 2.7), (41.6, 30.2), (3.3, 30.2)]
    shots = []
    for how in ("rect", "mesh", "indexed", "polygons", "triangle"):
        conn.clear(BLACK)
        conn.set_color(0xFFE08040)
        if how == "rect":
            conn.rect(3.3, 2.7, 41.6 - 3.3, 30.2 - 2.7)
        elif how == "mesh":
            conn.mesh([quad[0], quad[1], quad[2], quad[0], quad[2], quad[3]])
        elif how == "indexed":
            conn.mesh([Vertex(*p) for p in quad], indices=[0, 1, 2, 3], topology="triangle-fan")
        elif how == "polygons":
            conn.polygons([quad])
        else:
            c = 0xFFE08040
            conn.mesh([Vertex(*quad[0], color=c), Vertex(*quad[1], color=c),
                       Vertex(*quad[2], color=c), Vertex(*quad[0], color=c),
                       Vertex(*quad[2], color=c), Vertex(*quad[3], color=c)])
        show(conn)
        shots.append(pixels(conn.snapshot()))
    assert all(s == shots[0] for s in shots[1:])
    full = sum(rect_coverage(3.3, 2.7, 41.6 - 3.3, 30.2 - 2.7, px, py) == 1
               for px in range(W) for py in range(H))
    assert shots[0].count(0xFFE08040) == full


def test_triangle_shades_between_corner_colours(conn):
    conn.clear(BLACK)
    conn.set_aa("none")
    conn.triangle((0, 0), (W, 0), (0, H), colors=[0xFFFF0000, 0xFF00FF00, 0xFF0000FF])
    show(conn)
    p = pixels(conn.snapshot())
    # Barycentric weights at a pixel centre, computed here: each channel
    # is its corner's weight times 255.
    for px, py in ((0, 0), (10, 5), (20, 20), (30, 3)):
        cx, cy = px + 0.5, py + 0.5
        wg, wb = cx / W, cy / H
        wr = 1 - wg - wb
        got = p[py * W + px]
        for shift, wt in ((16, wr), (8, wg), (0, wb)):
            assert abs(channel(got, shift) - 255 * wt) <= 1.5, (px, py, shift)


def test_line_polyline_and_segments_agree(conn):
    """A polyline's lines drawn alone (with butt caps, no joins between
    separate segments) and as one segments batch give the same pixels."""
    pts = [(5.5, 5.5), (50.5, 5.5), (50.5, 40.5)]
    conn.set_stroke(3, "butt", "miter")
    conn.clear(BLACK)
    conn.line(*pts[0], *pts[1])
    conn.line(*pts[1], *pts[2])
    show(conn)
    lines = pixels(conn.snapshot())
    conn.clear(BLACK)
    conn.segments([(pts[0], pts[1]), (pts[1], pts[2])])
    show(conn)
    assert pixels(conn.snapshot()) == lines
    conn.clear(BLACK)
    conn.polyline(pts)
    show(conn)
    joined = pixels(conn.snapshot())
    # The horizontal run of a 3 px line: rows 4 .. 6 white between the ends.
    for py in range(H):
        want = 0xFFFFFFFF if 4 <= py <= 6 else BLACK
        assert joined[py * W + 20] == want
    assert joined != lines          # the miter join fills the corner the butt ends leave


def test_whole_pixels_go_as_int16_and_draw_the_same(conn):
    """Whole-pixel points within int16 go as int16 (Caps.I16): segments and
    polygons so sent draw what lines and polygons one by one draw; a point
    off the pixel grid or out of range keeps the whole call in doubles."""
    from rasterd import _args, _structs
    assert rasterd.Caps.I16 in conn.info.caps
    rng = random.Random(16)
    segs = [((rng.randint(-20, W + 20), rng.randint(-20, H + 20)),
             (rng.randint(-20, W + 20), rng.randint(-20, H + 20))) for _ in range(60)]
    segs.append(((-32768, 5), (32767, 30)))
    ends = _args.points([p for seg in segs for p in seg])
    narrow = _args.narrow16(ends)
    assert narrow is not None and [(p.x, p.y) for p in narrow] == [p for seg in segs for p in seg]
    assert isinstance(narrow[0], _structs.Point16)
    for bad in ([(0.5, 1)], [(32768, 0)], [(0, -32769)]):
        assert _args.narrow16(_args.points(bad)) is None
    conn.set_aa("none")
    conn.set_stroke(0, "butt", "miter")
    conn.set_color(0xFFE0A030)
    conn.clear(BLACK)
    for (x0, y0), (x1, y1) in segs:
        conn.line(x0, y0, x1, y1)
    show(conn)
    one = pixels(conn.snapshot())
    conn.clear(BLACK)
    conn.segments(segs)
    show(conn)
    assert pixels(conn.snapshot()) == one
    assert sum(p != BLACK for p in one) > 200
    tris = [[(rng.randint(-5, W + 5), rng.randint(-5, H + 5)) for _ in range(3)] for _ in range(20)]
    conn.clear(BLACK)
    for t in tris:
        conn.polygon(t)
    show(conn)
    one = pixels(conn.snapshot())
    conn.clear(BLACK)
    conn.polygons(tris)
    show(conn)
    assert pixels(conn.snapshot()) == one
    assert sum(p != BLACK for p in one) > 200


def test_tessellation_covers_the_polygon(conn):
    """The triangles' areas sum to the shoelace area and each is clockwise on screen."""
    random.seed(16)
    star = [(32 + (20 if i % 2 == 0 else 8) * math.cos(i * math.pi / 5),
             24 + (20 if i % 2 == 0 else 8) * math.sin(i * math.pi / 5)) for i in range(10)]
    tris = conn.tessellate(star)
    area = abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(star, star[1:] + star[:1]))) / 2
    total = 0.0
    for a, b, c in tris:
        cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        assert cross > 0
        total += cross / 2
    assert len(tris) >= 8 and abs(total - area) < 1e-9 * area


def test_fill_methods_agree(conn):
    shape = [(3, 3), (60, 10), (20, 44), (30, 8)]
    shots = []
    for method in ("scanline", "tessellate"):
        conn.clear(BLACK)
        conn.set_fill_method(method)
        conn.polygon(shape)
        show(conn)
        shots.append(pixels(conn.snapshot()))
    diff = max(abs(channel(a, 8) - channel(b, 8)) for a, b in zip(*shots))
    assert diff <= 1 and shots[0].count(BLACK) < W * H


@pytest.mark.parametrize("kind", ["bytes", "bytearray", "memoryview", "array"])
def test_texture_drawn_at_its_size_is_its_texels(conn, kind):
    random.seed(kind)
    tw, th = 13, 9
    texels = [0xFF000000 | random.getrandbits(24) for _ in range(tw * th)]
    raw = array.array("I", texels)
    data = {"bytes": raw.tobytes(), "bytearray": bytearray(raw.tobytes()),
            "memoryview": memoryview(raw), "array": raw}[kind]
    conn.clear(BLACK)
    conn.texture(5, data, tw, th)
    conn.image(5, 7, 4)
    show(conn)
    got = pixels(conn.snapshot(7, 4, tw, th))
    assert got == texels


def test_texture_stride_update_and_a8(conn):
    tw, th, stride = 4, 3, 4 * 4 + 8
    rows = bytearray()
    for j in range(th):
        rows += array.array("I", [0xFF000000 | (j * 4 + i) * 0x010101 for i in range(tw)]).tobytes()
        rows += b"\xee" * 8                      # padding the stride skips
    conn.clear(BLACK)
    conn.texture(1, bytes(rows), tw, th, stride=stride)
    conn.texture_update(1, 1, 1, array.array("I", [0xFFABCDEF] * 2), 2, 1)
    conn.image(1, 0, 0, filter="nearest")
    conn.texture(2, bytes([0, 255, 128]), 3, 1, format="a8")
    conn.image(2, 10, 10)
    show(conn)
    got = pixels(conn.snapshot(0, 0, tw, th))
    want = [0xFF000000 | (j * 4 + i) * 0x010101 for j in range(th) for i in range(tw)]
    want[1 * tw + 1] = want[1 * tw + 2] = 0xFFABCDEF
    assert got == want
    a8 = pixels(conn.snapshot(10, 10, 3, 1))
    assert a8[0] == BLACK and a8[1] == 0xFFFFFFFF and abs(channel(a8[2], 0) - 128) <= 1
    st = conn.stats()
    assert st.textures == 2 and st.texture_bytes >= 4 * (tw * th + 3)


def test_textured_mesh_samples_the_texture(conn):
    conn.clear(BLACK)
    conn.texture(3, array.array("I", [0xFF102030, 0xFF405060, 0xFF708090, 0xFFA0B0C0]), 2, 2)
    conn.set_texture(3, "nearest")
    conn.set_aa("none")
    quad = [Vertex(0, 0, uv=(0, 0)), Vertex(20, 0, uv=(1, 0)), Vertex(20, 20, uv=(1, 1)),
            Vertex(0, 20, uv=(0, 1))]
    conn.mesh(quad, indices=[0, 1, 2, 0, 2, 3])
    show(conn)
    p = pixels(conn.snapshot())
    assert (p[5 * W + 5], p[5 * W + 15], p[15 * W + 5], p[15 * W + 15]) == \
        (0xFF102030, 0xFF405060, 0xFF708090, 0xFFA0B0C0)


def test_image_quad_equals_image(conn):
    texels = array.array("I", [0xFF000000 | i * 0x030507 for i in range(16)])
    conn.texture(4, texels, 4, 4)
    conn.clear(BLACK)
    conn.image(4, 10, 10, 8, 8, filter="nearest")
    show(conn)
    a = conn.snapshot()
    conn.clear(BLACK)
    conn.image_quad(4, [(10, 10), (18, 10), (18, 18), (10, 18)], filter="nearest")
    show(conn)
    assert conn.snapshot() == a


def test_stencil_clips_as_the_clip_does(conn):
    """Drawing through a stencil made by a pixel-aligned rectangle equals
    drawing through a clip of that rectangle."""
    conn.clear(BLACK)
    conn.set_clip(8, 6, 20, 16)
    conn.set_color(0xFF3366CC)
    conn.polygon([(0, 0), (60, 5), (40, 47)])
    show(conn)
    clipped = conn.snapshot()
    conn.reset_clip()
    conn.clear(BLACK)
    conn.clear_stencil(0)
    conn.set_color_write(False)
    conn.set_stencil(True, "always", 1, op_pass="replace")
    conn.rect(8, 6, 20, 16)
    conn.set_color_write(True)
    conn.set_stencil(True, "equal", 1)
    conn.polygon([(0, 0), (60, 5), (40, 47)])
    conn.set_stencil(False)
    show(conn)
    assert conn.snapshot() == clipped
    assert conn.stats().stencil == W * H


def test_mask_zero_hides_drawing(conn):
    conn.clear(BLACK)
    conn.clear_mask(0)
    conn.set_mask(True)
    conn.rect(0, 0, W, H)
    conn.set_mask(False)
    conn.rect(0, 0, 4, 4)
    show(conn)
    p = pixels(conn.snapshot())
    assert p.count(0xFFFFFFFF) == 16 and p.count(BLACK) == W * H - 16
    conn.free_buffers(["mask"])
    assert conn.stats().mask == 0


def test_blend_add_and_accum_halve(conn):
    conn.clear(0xFF404040)
    conn.set_blend("add")
    conn.set_color(0xFF101010)
    conn.rect(0, 0, W, H)
    conn.set_blend(rasterd.Blend.SRC_OVER)
    conn.accum("load", 0.5)
    conn.accum("return", 1.0)
    show(conn)
    p = pixels(conn.snapshot())
    assert set(p) == {0xFF282828}          # (0x40 + 0x10) / 2


def test_motion_without_movement_is_the_polygon(conn):
    shape = [(5.5, 3.25), (50.75, 10.5), (30.25, 40.5)]
    conn.clear(BLACK)
    conn.polygon(shape)
    show(conn)
    still = conn.snapshot()
    conn.clear(BLACK)
    conn.motion([shape], samples=4, time="jitter", seed=9)
    show(conn)
    assert conn.snapshot() == still


def test_flood_fills_the_enclosed_region(conn):
    conn.clear(BLACK)
    conn.set_color(0xFFFFFFFF)
    conn.set_aa("none")
    conn.polygon([(10, 10), (30, 10), (30, 30), (10, 30)], [(12, 12), (12, 28), (28, 28), (28, 12)])
    conn.set_color(0xFFFF0000)
    conn.flood(20, 20)
    show(conn)
    p = pixels(conn.snapshot())
    assert p.count(0xFFFF0000) == 16 * 16 and p.count(0xFFFFFFFF) == 20 * 20 - 16 * 16


def test_depth_test_keeps_the_nearer_mesh(conn):
    conn.clear(BLACK)
    conn.set_depth(True, "less", True)
    conn.clear_depth(10.0)
    near = [Vertex(0, 0, 0xFF00FF00, z=1), Vertex(40, 0, 0xFF00FF00, z=1),
            Vertex(0, 40, 0xFF00FF00, z=1)]
    far = [Vertex(x, y, 0xFFFF0000, z=5) for x, y, *_ in near]
    conn.mesh(near)
    conn.mesh(far)
    conn.set_depth(False)
    show(conn)
    assert pixels(conn.snapshot(5, 5, 1, 1)) == [0xFF00FF00]
    assert conn.stats().depth > 0


def test_layer_moves_the_drawing(conn):
    conn.layer(20, 10, 30, 20)
    show(conn)
    conn.clear(BLACK)
    conn.rect(0, 0, 4, 4)
    show(conn)
    p = pixels(conn.snapshot())
    assert p[10 * W + 20] == 0xFFFFFFFF and p[0] != 0xFFFFFFFF
    assert conn.stats()[:2] == (30, 20)


def test_present_numbers_frames_and_waits(conn):
    frames = []
    for i in range(4):
        conn.clear(0xFF000000 | i)
        frames.append(conn.present())
        conn.wait_presented(frames[-1], timeout=5)
        assert conn.presented()[0] >= frames[-1]
    assert frames == [1, 2, 3, 4]
    shown, when = conn.presented()
    assert shown == 4 and when > 0


def test_memfd_texture_follows_its_damage(conn):
    tw, th = 5, 4
    fd = os.memfd_create("texels", os.MFD_ALLOW_SEALING)
    try:
        os.write(fd, array.array("I", [0xFF112233] * (tw * th)).tobytes())
        fcntl.fcntl(fd, fcntl.F_ADD_SEALS, fcntl.F_SEAL_SHRINK)
        conn.texture_memfd(8, fd, tw, th)
        conn.clear(BLACK)
        conn.image(8, 0, 0)
        show(conn)
        assert pixels(conn.snapshot(0, 0, tw, th)) == [0xFF112233] * (tw * th)
        os.pwrite(fd, array.array("I", [0xFF445566]).tobytes(), (2 * tw + 3) * 4)
        conn.texture_damage(8, 3, 2, 1, 1)
        conn.image(8, 0, 0)
        show(conn)
        want = [0xFF112233] * (tw * th)
        want[2 * tw + 3] = 0xFF445566
        assert pixels(conn.snapshot(0, 0, tw, th)) == want
    finally:
        os.close(fd)
    conn.free_texture(8)
    conn.image(8, 0, 0, 1, 1)
    with pytest.raises(rasterd.StateRefused):
        conn.sync()
