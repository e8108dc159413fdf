# SPDX-License-Identifier: MIT
"""Drawing state and drawing calls of a Connection (rd_set_*, rd_clear ... rd_flood,
rd_tessellate, rd_stats, rd_server_info)."""
import ctypes

from . import _args as a
from . import _structs as s
from ._lib import free
from .constants import (AA, AccumOp, Blend, Buffer, Cap, Caps, FillMethod, FillRule, FloodMode,
                        Func, Join, MaskOp, StencilOp, Time, Topology, VertexAttr)
from .records import Pose, ServerInfo, Stats, Vertex


class Drawing:
    """The state and drawing methods of Connection (which supplies _call and _round_trip)."""

    def set_color(self, color):
        """The colour of later lines, polygons and rectangles: 0xAARRGGBB or (r, g, b[, a])."""
        self._call("set_color", self._lib.rd_set_color, a.color(color))

    def set_aa(self, mode, seed=0):
        self._call("set_aa", self._lib.rd_set_aa, a.choice(AA, mode, "aa mode"),
                   a.integer(seed, "seed"))

    def set_stroke(self, width, cap=Cap.BUTT, join=Join.MITER, miter_limit=4.0):
        """Lines' width (<= 1: a hairline), caps, joins and miter limit (>= 1)."""
        self._call("set_stroke", self._lib.rd_set_stroke, a.float32(width, "width", 0.0),
                   a.choice(Cap, cap, "cap"), a.choice(Join, join, "join"),
                   a.float32(miter_limit, "miter_limit", 1.0))

    def set_fill_rule(self, rule):
        self._call("set_fill_rule", self._lib.rd_set_fill_rule,
                   a.choice(FillRule, rule, "fill rule"))

    def set_clip(self, x, y, w, h):
        self._call("set_clip", self._lib.rd_set_clip, a.integer(x, "x", a.I32_MIN, a.I32_MAX),
                   a.integer(y, "y", a.I32_MIN, a.I32_MAX), a.integer(w, "w"),
                   a.integer(h, "h"))

    def reset_clip(self):
        self._call("reset_clip", self._lib.rd_reset_clip)

    def set_blend(self, op):
        self._call("set_blend", self._lib.rd_set_blend, a.choice(Blend, op, "blend"))

    def set_fill_method(self, method):
        self._call("set_fill_method", self._lib.rd_set_fill_method,
                   a.choice(FillMethod, method, "fill method"))

    def set_depth(self, enable, func=Func.LESS, write=True):
        self._call("set_depth", self._lib.rd_set_depth, a.flag(enable, "enable"),
                   a.choice(Func, func, "depth func"), a.flag(write, "write"))

    def clear_depth(self, z):
        self._call("clear_depth", self._lib.rd_clear_depth, a.float32(z, "z"))

    def free_buffers(self, buffers=Buffer.ALL):
        self._call("free_buffers", self._lib.rd_free_buffers, a.bits(Buffer, buffers, "buffers"))

    def set_stencil(self, enable, func=Func.ALWAYS, ref=0, mask=0xFF, op_fail=StencilOp.KEEP,
                    op_pass=StencilOp.KEEP, write_mask=0xFF):
        self._call("set_stencil", self._lib.rd_set_stencil, a.flag(enable, "enable"),
                   a.choice(Func, func, "stencil func"), a.integer(ref, "ref", 0, a.U8_MAX),
                   a.integer(mask, "mask", 0, a.U8_MAX),
                   a.choice(StencilOp, op_fail, "stencil op"),
                   a.choice(StencilOp, op_pass, "stencil op"),
                   a.integer(write_mask, "write_mask", 0, a.U8_MAX))

    def clear_stencil(self, value):
        self._call("clear_stencil", self._lib.rd_clear_stencil,
                   a.integer(value, "value", 0, a.U8_MAX))

    def set_mask(self, use, write=False, op=MaskOp.REPLACE):
        self._call("set_mask", self._lib.rd_set_mask, a.flag(use, "use"), a.flag(write, "write"),
                   a.choice(MaskOp, op, "mask op"))

    def clear_mask(self, value):
        self._call("clear_mask", self._lib.rd_clear_mask, a.integer(value, "value", 0, a.U8_MAX))

    def set_color_write(self, enable):
        self._call("set_color_write", self._lib.rd_set_color_write, a.flag(enable, "enable"))

    def layer(self, x=0, y=0, w=0, h=0, z=0, visible=True):
        """Place the layer on the display (w, h of 0: the display's size); at the next present."""
        self._call("layer", self._lib.rd_layer, a.integer(x, "x", a.I32_MIN, a.I32_MAX),
                   a.integer(y, "y", a.I32_MIN, a.I32_MAX), a.integer(w, "w"),
                   a.integer(h, "h"), a.integer(z, "z", a.I32_MIN, a.I32_MAX),
                   a.flag(visible, "visible"))

    # --- drawing ------------------------------------------------------------

    def clear(self, color):
        """Replace every pixel inside the clip by color (no blending)."""
        self._call("clear", self._lib.rd_clear, a.color(color))

    def line(self, x0, y0, x1, y1):
        self._call("line", self._lib.rd_line_d, a.real(x0, "x0"), a.real(y0, "y0"),
                   a.real(x1, "x1"), a.real(y1, "y1"))

    def rect(self, x, y, w, h):
        w, h = a.real(w, "w"), a.real(h, "h")
        if w < 0 or h < 0:
            raise ValueError(f"w and h must be >= 0, not {w}, {h}")
        self._call("rect", self._lib.rd_rect_d, a.real(x, "x"), a.real(y, "y"), w, h)

    def _points_call(self, name, pts, *rest):
        """rd_NAME16 when the daemon takes int16 points and every value is one, else rd_NAME_d:
        the same pixels, in a quarter of the bytes."""
        narrow = a.narrow16(pts) if Caps.I16 in self.info.caps else None
        if narrow is not None:
            self._call(name, getattr(self._lib, f"rd_{name}16"), narrow, *rest)
        else:
            self._call(name, getattr(self._lib, f"rd_{name}_d"), pts, *rest)

    def polyline(self, points, closed=False):
        """Connected lines through (x, y) points (a sequence or an (N, 2) array)."""
        pts = a.points(points)
        self._points_call("polyline", pts, len(pts), a.flag(closed, "closed"))

    def polygon(self, *contours):
        """A filled polygon of one or more contours (each a sequence of (x, y) or an (N, 2) array)."""
        pts, counts, n = a.contours(contours)
        self._points_call("polygon", pts, counts, n)

    def segments(self, segments):
        """Separate lines, one request: a sequence of ((x0, y0), (x1, y1))."""
        ends = a.points([p for seg in self._pairs(segments) for p in seg], "segments")
        self._points_call("segments", ends, len(ends) // 2)

    @staticmethod
    def _pairs(segments):
        if isinstance(segments, (str, bytes)) or not hasattr(segments, "__iter__"):
            raise TypeError("segments must be a sequence of ((x0, y0), (x1, y1))")
        out = list(segments)
        for i, seg in enumerate(out):
            if not hasattr(seg, "__len__") or len(seg) != 2:
                raise TypeError(f"segments[{i}] must be a pair of points, not {seg!r}")
        return out

    def polygons(self, polygons):
        """Separate one-contour polygons, one request, each filled on its own."""
        pts, counts, n = a.contours(polygons, "polygons")
        self._points_call("polygons", pts, counts, n)

    def mesh(self, vertices, indices=None, topology=Topology.TRIANGLES):
        """A triangle mesh drawn as one shape. vertices: Vertex records or (x, y) pairs;
        the attributes sent are those the vertices set (all alike)."""
        if isinstance(vertices, (str, bytes)) or not hasattr(vertices, "__len__"):
            raise TypeError("vertices must be a sequence of Vertex or (x, y)")
        arr = (s.Vertex * len(vertices))()
        attrs = None
        for i, v in enumerate(vertices):
            if not isinstance(v, Vertex):
                try:
                    v = Vertex(*v)
                except TypeError:
                    raise TypeError(f"vertices[{i}] must be a Vertex or (x, y), not {v!r}") from None
            these = ((VertexAttr.COLOR if v.color is not None else 0)
                     | (VertexAttr.Z if v.z is not None else 0)
                     | (VertexAttr.W if v.w is not None else 0)
                     | (VertexAttr.UV if v.uv is not None else 0))
            if attrs is None:
                attrs = these
            elif these != attrs:
                raise ValueError(f"vertices[{i}] sets other attributes than vertices[0]")
            c = arr[i]
            c.x, c.y = a.real(v.x, f"vertices[{i}].x"), a.real(v.y, f"vertices[{i}].y")
            c.z = a.real(v.z, f"vertices[{i}].z") if v.z is not None else 0.0
            c.w = a.real(v.w, f"vertices[{i}].w") if v.w is not None else 1.0
            if c.w <= 0:
                raise ValueError(f"vertices[{i}].w must be > 0, not {c.w}")
            if v.uv is not None:
                try:
                    u, vv = v.uv
                except (TypeError, ValueError):
                    raise TypeError(f"vertices[{i}].uv must be a (u, v) pair") from None
                c.u, c.v = a.real(u, f"vertices[{i}].u"), a.real(vv, f"vertices[{i}].v")
            if v.color is not None:
                c.color = a.color(v.color, f"vertices[{i}].color")
        topology = a.choice(Topology, topology, "topology")
        if indices is None:
            idx, nidx, count = None, 0, len(arr)
        else:
            if isinstance(indices, (str, bytes)) or not hasattr(indices, "__len__"):
                raise TypeError("indices must be a sequence of ints")
            idx = (ctypes.c_uint32 * len(indices))(
                *[a.integer(k, f"indices[{j}]", 0, max(len(arr) - 1, 0)) for j, k in enumerate(indices)])
            nidx = count = len(idx)
        if topology == Topology.TRIANGLES and count % 3:
            raise ValueError(f"a triangle list needs a multiple of 3 vertices, not {count}")
        self._call("mesh", self._lib.rd_mesh, arr, len(arr), idx, nidx, topology, attrs or 0)

    def triangle(self, p0, p1, p2, colors=None):
        """One triangle, in the current colour or shaded between its corners' colours."""
        pts = a.points([p0, p1, p2], "corners")
        if colors is None:
            self.mesh([Vertex(p.x, p.y) for p in pts])
            return
        if not hasattr(colors, "__len__") or len(colors) != 3:
            raise TypeError("colors must be three colours")
        self.mesh([Vertex(p.x, p.y, a.color(c, f"colors[{i}]"))
                   for i, (p, c) in enumerate(zip(pts, colors))])

    def tessellate(self, *contours):
        """The polygon's triangles under the fill rule, drawing nothing: [((ax, ay), (bx, by), (cx, cy))]."""
        pts, counts, n = a.contours(contours)
        tris = ctypes.POINTER(s.Triangle)()
        count = ctypes.c_uint32()
        err = s.Error()
        r = self._round_trip("tessellate", self._lib.rd_tessellate, pts, counts, n,
                             ctypes.byref(tris), ctypes.byref(count), ctypes.byref(err))
        if r < 0:
            raise self._refusal(r, err, "tessellate")
        try:
            return [((t.a.x, t.a.y), (t.b.x, t.b.y), (t.c.x, t.c.y))
                    for t in tris[:count.value]]
        finally:
            free(tris)

    def motion(self, contours, samples, time=Time.REGULAR, seed=0, pivot=(0.0, 0.0),
               start=Pose(), end=Pose()):
        """A polygon (a sequence of contours) moving from pose start to pose end over the
        shutter interval, blurred by samples (1 .. 256) time samples."""
        pts, counts, n = a.contours(contours)
        m = s.Motion()
        pv = a.points([pivot], "pivot")[0]
        m.pivot.x, m.pivot.y = pv.x, pv.y
        for name, pose, dst in (("start", start, m.from_), ("end", end, m.to)):
            if not isinstance(pose, Pose):
                try:
                    pose = Pose(*pose)
                except TypeError:
                    raise TypeError(f"{name} must be a Pose or (tx, ty, angle, scale)") from None
            dst.tx, dst.ty = a.real(pose.tx, f"{name}.tx"), a.real(pose.ty, f"{name}.ty")
            dst.angle = a.real(pose.angle, f"{name}.angle")
            dst.scale = a.real(pose.scale, f"{name}.scale")
            if dst.scale <= 0:
                raise ValueError(f"{name}.scale must be > 0, not {dst.scale}")
        m.samples = a.integer(samples, "samples", 1, 256)
        m.time = a.choice(Time, time, "time")
        m.seed = a.integer(seed, "seed")
        self._call("motion", self._lib.rd_motion, pts, counts, n, ctypes.byref(m))

    def accum(self, op, value):
        self._call("accum", self._lib.rd_accum, a.choice(AccumOp, op, "accum op"),
                   a.float32(value, "value"))

    def flood(self, x, y, mode=FloodMode.SEED, connectivity=4, boundary=0, tolerance=0):
        if connectivity not in (4, 8) or isinstance(connectivity, bool):
            raise ValueError(f"connectivity must be 4 or 8, not {connectivity!r}")
        self._call("flood", self._lib.rd_flood, a.integer(x, "x", a.I32_MIN, a.I32_MAX),
                   a.integer(y, "y", a.I32_MIN, a.I32_MAX),
                   a.choice(FloodMode, mode, "flood mode"), connectivity,
                   a.color(boundary, "boundary"), a.integer(tolerance, "tolerance", 0, 255))

    def stats(self):
        """The memory the layer and textures hold (a round trip)."""
        out = s.Stats()
        self._round_trip("stats", self._lib.rd_stats, ctypes.byref(out), errno_refusal=True)
        return Stats(*(getattr(out, f) for f, _ in s.Stats._fields_))

    def server_info(self):
        """The daemon's version, the backend it drives and the backends built in (a round trip)."""
        out = s.ServerInfo()
        self._round_trip("server_info", self._lib.rd_server_info, ctypes.byref(out),
                         errno_refusal=True)
        text = [getattr(out, f).decode("utf-8", "replace") for f, _ in s.ServerInfo._fields_]
        return ServerInfo(text[0], text[1], tuple(text[2].split()))

