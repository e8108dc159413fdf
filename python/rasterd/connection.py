# SPDX-License-Identifier: MIT
"""Connection: one connection to the daemon and every call of rasterd.h on it.

Each method checks its arguments (TypeError, ValueError), then makes its
librasterd call; a negative return becomes a RasterdError (errors.py).
The connection remembers which method queued each request since the last
sync, so that a refusal reported later names the method as well as the
request number and the daemon's words.
"""
import bisect
import ctypes
import errno
import math
import os

from . import _args as a
from . import _structs as s
from . import errors
from ._lib import free, library
from .constants import (AA, AccumOp, Align, Baseline, Blend, Buffer, Cap, Caps, Direction,
                        Event, FillMethod, FillRule, Filter, FloodMode, Format, Func, Hinting,
                        Join, MaskOp, MAX_FONT_BYTES, MAX_FONT_NAME, MAX_TEXT, MAX_TEXTURE_SIDE,
                        PowerReason, StencilOp, TEXEL_BYTES, TexelFormat, Time, Topology,
                        VertexAttr, Wrap, BRIGHTNESS_NONE)
from .records import (Info, InputEvent, Pose, PowerEvent, Stats, TextExtents, TextStyle,
                      Vertex)

FLOAT32_MAX = 3.4028234663852886e38
# Names of the requests since the last sync kept at most (the oldest are forgotten).
_MAX_NAMES = 4096


def _float32(value, what, lo=-FLOAT32_MAX):
    v = a.real(value, what)
    if not lo <= v <= FLOAT32_MAX:
        raise ValueError(f"{what} must be in {lo:g} .. {FLOAT32_MAX:g}, not {v}")
    return v


def _side(value, what):
    return a.integer(value, what, 1, MAX_TEXTURE_SIDE)


def _path(value, what):
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if isinstance(value, str):
        value = os.fsencode(value)
    if not isinstance(value, bytes):
        raise TypeError(f"{what} must be a str, bytes or path, not {type(value).__name__}")
    if b"\0" in value:
        raise ValueError(f"{what} must not hold a NUL byte")
    return value


class Connection:
    """A connection to rasterd; a context manager that disconnects on exit.

    socket: the daemon's socket path; None means $RASTERD_SOCKET, else
    the library's default (/run/rasterd/rasterd.sock).
    """

    def __init__(self, socket=None, *, _fd=None):
        self._lib = library()
        self._conn = None
        self._names = []       # (first request, method name), ascending
        self._frame = 0        # the last frame presented
        self._sizes = {}       # texture id: (width, height), for image()
        handle = ctypes.c_void_p()
        if _fd is not None:
            r = self._lib.rd_connect_fd(_fd, ctypes.byref(handle))
            where = f"descriptor {_fd}"
        else:
            path = None if socket is None else _path(socket, "socket")
            r = self._lib.rd_connect(path, ctypes.byref(handle))
            where = os.fsdecode(path) if path is not None else "the default socket"
        if r < 0:
            raise errors.ConnectError(-r, "connect", message=f"{where}: {os.strerror(-r)}")
        self._conn = handle
        i = self._lib.rd_info(handle).contents
        self.info = Info(i.version, i.width, i.height, Format(i.format), Caps(i.caps),
                         i.max_message, i.max_points, i.max_contours, i.max_clients,
                         i.max_client_memory)

    @classmethod
    def from_fd(cls, fd):
        """Connect over an already connected stream socket; takes ownership of fd."""
        return cls(_fd=a.integer(fd, "fd", 0, a.I32_MAX))

    # --- lifetime ---------------------------------------------------------

    def close(self):
        """Send what is queued and disconnect; later calls raise ValueError. Idempotent."""
        if self._conn is not None:
            conn, self._conn = self._conn, None
            self._lib.rd_disconnect(conn)

    @property
    def closed(self):
        return self._conn is None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        if getattr(self, "_conn", None) is not None:
            self.close()

    def _handle(self):
        if self._conn is None:
            raise ValueError("the connection is closed")
        return self._conn

    # --- calling librasterd -------------------------------------------------

    def _call(self, name, fn, *args):
        conn = self._handle()
        before = self._lib.rd_last_request(conn)
        r = fn(conn, *args)
        if r < 0:
            raise errors.from_errno(-r, name)
        if self._lib.rd_last_request(conn) != before:
            self._note(before + 1, name)
        return r

    def _note(self, first, name):
        if len(self._names) >= _MAX_NAMES:
            del self._names[:_MAX_NAMES // 2]
        self._names.append((first, name))

    def request_name(self, request):
        """The method that queued request (since the last sync), or "request N"."""
        i = bisect.bisect_right(self._names, (request, "\U0010ffff")) - 1
        if i >= 0 and self._names[i][0] <= request:
            return self._names[i][1]
        return f"request {request}"

    def _refusal(self, r, err, name):
        """The error of a round trip's negative return r with its struct rd_error."""
        if err.request:
            return errors.refused(-r, self.request_name(err.request) if name is None else name,
                                  err.request, err.code,
                                  err.message.decode("utf-8", "replace"))
        return errors.from_errno(-r, name or "sync")

    @property
    def last_request(self):
        """The number of the last request queued (1 after connecting)."""
        return self._lib.rd_last_request(self._handle())

    def fileno(self):
        """The socket, for poll()/selectors: when readable, call dispatch()."""
        return self._lib.rd_fd(self._handle())

    def dispatch(self):
        """Handle the events that have arrived, without blocking; the number handled."""
        return self._call("dispatch", self._lib.rd_dispatch)

    def flush(self):
        """Write what is queued now."""
        self._call("flush", self._lib.rd_flush)

    # --- state --------------------------------------------------------------

    def set_color(self, color):
        """The colour of later lines, polygons and rectangles: 0xAARRGGBB or (r, g, b[, a])."""
        self._call("set_color", self._lib.rd_set_color, a.color(color))

    def set_aa(self, mode, seed=0):
        self._call("set_aa", self._lib.rd_set_aa, a.choice(AA, mode, "aa mode"),
                   a.integer(seed, "seed"))

    def set_stroke(self, width, cap=Cap.BUTT, join=Join.MITER, miter_limit=4.0):
        """Lines' width (<= 1: a hairline), caps, joins and miter limit (>= 1)."""
        self._call("set_stroke", self._lib.rd_set_stroke, _float32(width, "width", 0.0),
                   a.choice(Cap, cap, "cap"), a.choice(Join, join, "join"),
                   _float32(miter_limit, "miter_limit", 1.0))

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
        self._call("clear_depth", self._lib.rd_clear_depth, _float32(z, "z"))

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

    def polyline(self, points, closed=False):
        """Connected lines through (x, y) points (a sequence or an (N, 2) array)."""
        pts = a.points(points)
        self._call("polyline", self._lib.rd_polyline_d, pts, len(pts), a.flag(closed, "closed"))

    def polygon(self, *contours):
        """A filled polygon of one or more contours (each a sequence of (x, y) or an (N, 2) array)."""
        pts, counts, n = a.contours(contours)
        self._call("polygon", self._lib.rd_polygon_d, pts, counts, n)

    def segments(self, segments):
        """Separate lines, one request: a sequence of ((x0, y0), (x1, y1))."""
        ends = a.points([p for seg in self._pairs(segments) for p in seg], "segments")
        self._call("segments", self._lib.rd_segments_d, ends, len(ends) // 2)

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
        self._call("polygons", self._lib.rd_polygons_d, pts, counts, n)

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
                   _float32(value, "value"))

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

    # --- textures -----------------------------------------------------------

    def _texels(self, data, width, height, fmt, stride):
        """(width, height, pointer, keep, stride) of texel data, checked to hold every row."""
        if (width is None or height is None) and hasattr(data, "shape") and len(data.shape) >= 2:
            height = data.shape[0] if height is None else height
            width = data.shape[1] if width is None else width
        if width is None or height is None:
            raise TypeError("width and height are needed unless data is a 2-D array")
        width, height = _side(width, "width"), _side(height, "height")
        row = width * TEXEL_BYTES[fmt]
        stride = row if stride is None else a.integer(stride, "stride")
        if stride < row:
            raise ValueError(f"stride {stride} is shorter than a row of {row} bytes")
        ptr, keep, n = a.readable(data, "data")
        need = stride * (height - 1) + row
        if n < need:
            raise ValueError(f"data holds {n} bytes, {width}x{height} {fmt.name} needs {need}")
        return width, height, ptr, keep, stride

    def texture(self, id, data=None, width=None, height=None, format=TexelFormat.ARGB8888,
                stride=None):
        """Make texture id from data (bytes, any buffer, a numpy array; None: transparent)."""
        id = a.integer(id, "id", 1)
        fmt = a.choice(TexelFormat, format, "texel format")
        if data is None:
            width, height = _side(width, "width"), _side(height, "height")
            ptr, keep, stride = None, None, 0
        else:
            width, height, ptr, keep, stride = self._texels(data, width, height, fmt, stride)
        self._call("texture", self._lib.rd_texture, id, width, height, fmt, ptr, stride)
        del keep
        self._sizes[id] = (width, height)

    def texture_update(self, id, x, y, data, width=None, height=None,
                       format=TexelFormat.ARGB8888, stride=None):
        """Write a rectangle of texture id at (x, y) from data, in the texture's format."""
        id = a.integer(id, "id", 1)
        x, y = a.integer(x, "x", 0, MAX_TEXTURE_SIDE - 1), a.integer(y, "y", 0, MAX_TEXTURE_SIDE - 1)
        fmt = a.choice(TexelFormat, format, "texel format")
        width, height, ptr, keep, stride = self._texels(data, width, height, fmt, stride)
        if x + width > MAX_TEXTURE_SIDE or y + height > MAX_TEXTURE_SIDE:
            raise ValueError(f"the rectangle reaches past {MAX_TEXTURE_SIDE}")
        self._call("texture_update", self._lib.rd_texture_update, id, x, y, width, height, fmt,
                   ptr, stride)
        del keep

    def texture_memfd(self, id, fd, width, height, format=TexelFormat.ARGB8888, offset=0,
                      stride=None):
        """Make texture id of texels in a memfd sealed against shrinking (the caller keeps fd)."""
        id = a.integer(id, "id", 1)
        fd = a.integer(fd, "fd", 0, a.I32_MAX)
        width, height = _side(width, "width"), _side(height, "height")
        fmt = a.choice(TexelFormat, format, "texel format")
        row = width * TEXEL_BYTES[fmt]
        stride = row if stride is None else a.integer(stride, "stride")
        if stride < row:
            raise ValueError(f"stride {stride} is shorter than a row of {row} bytes")
        self._call("texture_memfd", self._lib.rd_texture_memfd, id, width, height, fmt, fd,
                   a.integer(offset, "offset", 0, (1 << 64) - 1), stride)
        self._sizes[id] = (width, height)

    def texture_damage(self, id, x, y, w, h):
        self._call("texture_damage", self._lib.rd_texture_damage, a.integer(id, "id", 1),
                   a.integer(x, "x"), a.integer(y, "y"), a.integer(w, "w", 1),
                   a.integer(h, "h", 1))

    def free_texture(self, id):
        self._call("free_texture", self._lib.rd_free_texture, a.integer(id, "id", 1))
        self._sizes.pop(id, None)

    def set_texture(self, id, filter=Filter.BILINEAR, wrap_u=Wrap.CLAMP, wrap_v=None):
        """The texture of later meshes with uv (id 0: none); wrap_v defaults to wrap_u."""
        wrap_u = a.choice(Wrap, wrap_u, "wrap")
        self._call("set_texture", self._lib.rd_set_texture, a.integer(id, "id"),
                   a.choice(Filter, filter, "filter"), wrap_u,
                   wrap_u if wrap_v is None else a.choice(Wrap, wrap_v, "wrap"))

    def image(self, id, x, y, w=None, h=None, filter=Filter.BILINEAR):
        """Draw texture id into x, y, w, h (w, h None: the size it was made with here)."""
        id = a.integer(id, "id", 1)
        if w is None or h is None:
            if id not in self._sizes:
                raise ValueError(f"texture {id} was not made on this connection: give w and h")
            w, h = self._sizes[id]
        w, h = a.real(w, "w"), a.real(h, "h")
        if w < 0 or h < 0:
            raise ValueError(f"w and h must be >= 0, not {w}, {h}")
        self._call("image", self._lib.rd_image, id, a.real(x, "x"), a.real(y, "y"), w, h,
                   a.choice(Filter, filter, "filter"))

    def image_quad(self, id, quad, filter=Filter.BILINEAR):
        """Draw texture id into a convex quad: its top-left, top-right, bottom-right, bottom-left."""
        q = a.points(quad, "quad")
        if len(q) != 4:
            raise ValueError(f"quad must have 4 corners, not {len(q)}")
        self._call("image_quad", self._lib.rd_image_quad, a.integer(id, "id", 1), q,
                   a.choice(Filter, filter, "filter"))

    # --- frames ---------------------------------------------------------------

    def present(self):
        """Publish what has been drawn as the next frame; its number (1, 2, ...)."""
        self._frame = self._call("present", self._lib.rd_present)
        return self._frame

    def wait_presented(self, frame=None, timeout=None):
        """Wait until frame (default: the last presented) is on the screen; timeout in
        seconds (None: no limit). Raises WaitTimeout."""
        frame = self._frame if frame is None else a.integer(frame, "frame")
        if frame > self._frame:
            raise ValueError(f"frame {frame} is not presented yet (last {self._frame})")
        if timeout is None:
            ms = -1
        else:
            t = a.real(timeout, "timeout")
            if t < 0:
                raise ValueError(f"timeout must be >= 0, not {t}")
            ms = min(math.ceil(t * 1000), a.I32_MAX)
        self._call("wait_presented", self._lib.rd_wait_presented, frame, ms)

    def presented(self):
        """(the newest frame known on the screen, when it got there in CLOCK_MONOTONIC ns)."""
        t = ctypes.c_uint64()
        return self._lib.rd_presented(self._handle(), ctypes.byref(t)), t.value

    def sync(self):
        """Wait until the daemon has handled everything queued; raise the first refusal since
        the last sync as a RefusedError naming the request."""
        err = s.Error()
        r = self._lib.rd_sync(self._handle(), ctypes.byref(err))
        try:
            if r < 0:
                raise self._refusal(r, err, None)
        finally:
            self._names.clear()

    def _round_trip(self, name, fn, *args, errno_refusal=False):
        """A call that blocks for its answer: its request is the last queued one."""
        conn = self._handle()
        before = self._lib.rd_last_request(conn)
        r = fn(conn, *args)
        last = self._lib.rd_last_request(conn)
        if last != before:
            self._note(before + 1, name)
        if r < 0 and errno_refusal:
            if -r in (errno.ECONNRESET, errno.EPROTO) or last == before:
                raise errors.from_errno(-r, name)
            raise errors.refusal_from_errno(-r, name, last)
        return r

    def _snapshot_rect(self, x, y, w, h):
        x, y = a.integer(x, "x", a.I32_MIN, a.I32_MAX), a.integer(y, "y", a.I32_MIN, a.I32_MAX)
        if (w is None) != (h is None):
            raise ValueError("give both w and h, or neither (the whole display)")
        if w is None:
            w, h = self.info.width, self.info.height
        w, h = a.integer(w, "w", 1), a.integer(h, "h", 1)
        return x, y, w, h

    def snapshot_into(self, buffer, x=0, y=0, w=None, h=None):
        """Copy a rectangle of the composed display (default the whole) into a writable buffer
        of at least w * h * 4 bytes: 0xffRRGGBB native-endian uint32s, row after row."""
        x, y, w, h = self._snapshot_rect(x, y, w, h)
        ptr, keep, n = a.readable(buffer, "buffer")
        if isinstance(keep, bytes):
            raise TypeError("buffer must be writable")
        if n < w * h * 4:
            raise ValueError(f"buffer holds {n} bytes, {w}x{h} pixels need {w * h * 4}")
        self._round_trip("snapshot", self._lib.rd_snapshot, x, y, w, h, ptr, errno_refusal=True)
        del keep
        return w, h

    def snapshot(self, x=0, y=0, w=None, h=None):
        """The composed display (or a rectangle) as bytes: w * h native-endian uint32s 0xffRRGGBB."""
        x, y, w, h = self._snapshot_rect(x, y, w, h)
        buf = bytearray(w * h * 4)
        self.snapshot_into(buf, x, y, w, h)
        return bytes(buf)

    def snapshot_array(self, x=0, y=0, w=None, h=None):
        """The composed display (or a rectangle) as a numpy uint32 array of shape (h, w)."""
        try:
            import numpy
        except ImportError:
            raise ImportError("snapshot_array needs numpy; snapshot() gives bytes") from None
        x, y, w, h = self._snapshot_rect(x, y, w, h)
        out = numpy.empty((h, w), dtype=numpy.uint32)
        self.snapshot_into(out, x, y, w, h)
        return out

    # --- text -----------------------------------------------------------------

    def font_open(self, id, path, index=0):
        """Open font id from a file the daemon reads (an absolute path)."""
        p = _path(path, "path")
        if not p.startswith(b"/") or len(p) > MAX_FONT_NAME:
            raise ValueError(f"path must be absolute and at most {MAX_FONT_NAME} bytes")
        self._call("font_open", self._lib.rd_font_open, a.integer(id, "id", 1), p,
                   a.integer(index, "index"))

    def font_match(self, id, pattern):
        """Open font id as the daemon's fontconfig matches pattern ("DejaVu Sans:bold")."""
        if not isinstance(pattern, str):
            raise TypeError(f"pattern must be a str, not {type(pattern).__name__}")
        p = pattern.encode()
        if not p or len(p) > MAX_FONT_NAME or b"\0" in p:
            raise ValueError(f"pattern must be 1 .. {MAX_FONT_NAME} bytes without NUL")
        self._call("font_match", self._lib.rd_font_match, a.integer(id, "id", 1), p)

    def font_data(self, id, data, index=0):
        """Open font id from font bytes (bytes or any buffer), sent in a sealed memfd."""
        id = a.integer(id, "id", 1)
        ptr, keep, n = a.readable(data, "data")
        if not 1 <= n <= MAX_FONT_BYTES:
            raise ValueError(f"data must be 1 .. {MAX_FONT_BYTES} bytes, not {n}")
        self._call("font_data", self._lib.rd_font_data, id, ptr, n, a.integer(index, "index"))
        del keep

    def font_memfd(self, id, fd, offset=0, length=None, index=0):
        """Open font id from bytes [offset, offset + length) of a sealed memfd (the caller keeps fd)."""
        fd = a.integer(fd, "fd", 0, a.I32_MAX)
        offset = a.integer(offset, "offset", 0, (1 << 63) - 1)
        if length is None:
            length = os.fstat(fd).st_size - offset
        length = a.integer(length, "length", 1, MAX_FONT_BYTES)
        self._call("font_memfd", self._lib.rd_font_memfd, a.integer(id, "id", 1), fd, offset,
                   length, a.integer(index, "index"))

    def font_close(self, id):
        self._call("font_close", self._lib.rd_font_close, a.integer(id, "id", 1))

    @staticmethod
    def _style(style, fields):
        if style is None:
            if "font" not in fields:
                raise TypeError("give a style or font=")
            style = TextStyle(fields.pop("font"))
        elif not isinstance(style, TextStyle):
            raise TypeError(f"style must be a TextStyle, not {type(style).__name__}")
        try:
            style = style._replace(**fields)
        except ValueError as e:
            raise TypeError(f"unknown text style field: {e}") from None
        c = s.TextStyle()
        c.font = a.integer(style.font, "font", 1)
        c.fallback = a.integer(style.fallback, "fallback")
        c.size = a.real(style.size, "size")
        if c.size <= 0:
            raise ValueError(f"size must be > 0, not {c.size}")
        if not hasattr(style.matrix, "__len__") or len(style.matrix) != 4:
            raise TypeError("matrix must be 4 numbers (xx, xy, yx, yy)")
        for i, v in enumerate(style.matrix):
            c.m[i] = a.real(v, f"matrix[{i}]")
        c.align = a.choice(Align, style.align, "align")
        c.baseline = a.choice(Baseline, style.baseline, "baseline")
        c.direction = a.choice(Direction, style.direction, "direction")
        c.hinting = a.choice(Hinting, style.hinting, "hinting")
        if style.language is not None:
            if not isinstance(style.language, str):
                raise TypeError("language must be a str (a BCP 47 tag) or None")
            lang = style.language.encode()
            if not 1 <= len(lang) <= 7 or not all(ch.isalnum() or ch == "-" for ch in style.language):
                raise ValueError(f"language must be 1 .. 7 letters, digits or '-', not {style.language!r}")
            c.language = lang
        return c

    @staticmethod
    def _utf8(text):
        if isinstance(text, str):
            b = text.encode("utf-8")
        elif isinstance(text, (bytes, bytearray)):
            b = bytes(text)
        else:
            raise TypeError(f"text must be a str or UTF-8 bytes, not {type(text).__name__}")
        if len(b) > MAX_TEXT:
            raise ValueError(f"text must be at most {MAX_TEXT} bytes of UTF-8, not {len(b)}")
        return b

    def text(self, x, y, text, style=None, **fields):
        """Draw a line of text at origin (x, y): style a TextStyle, or its fields (font= ...)."""
        c = self._style(style, fields)
        b = self._utf8(text)
        self._call("text", self._lib.rd_text, a.real(x, "x"), a.real(y, "y"), b, len(b),
                   ctypes.byref(c))

    def measure(self, x, y, text, style=None, **fields):
        """What text() with these arguments would cover (a round trip), as TextExtents."""
        c = self._style(style, fields)
        b = self._utf8(text)
        out = s.TextExtents()
        err = s.Error()
        r = self._round_trip("measure", self._lib.rd_text_measure, a.real(x, "x"),
                             a.real(y, "y"), b, len(b), ctypes.byref(c), ctypes.byref(out),
                             ctypes.byref(err))
        if r < 0:
            raise self._refusal(r, err, "measure")
        return TextExtents(*(getattr(out, f) for f, _ in s.TextExtents._fields_))

    # --- panel ----------------------------------------------------------------

    def subscribe(self, events=Event.ALL):
        """The panel events wanted (Event flags, names, or 0 for none), replacing the last set."""
        self._call("subscribe", self._lib.rd_subscribe, a.bits(Event, events, "events"))

    def blank(self, blank=True):
        self._call("blank", self._lib.rd_blank, a.flag(blank, "blank"))

    def set_brightness(self, percent):
        self._call("set_brightness", self._lib.rd_set_brightness,
                   a.integer(percent, "percent", 0, 100))

    def next_input(self):
        """The oldest queued button event, or None."""
        ev = s.Input()
        if self._lib.rd_next_input(self._handle(), ctypes.byref(ev)) != 1:
            return None
        return InputEvent(ev.seq, ev.button, ev.pressed, ev.time_ns,
                          ev.name.decode("utf-8", "replace"))

    def next_power(self):
        """The oldest queued power event, or None."""
        ev = s.Power()
        if self._lib.rd_next_power(self._handle(), ctypes.byref(ev)) != 1:
            return None
        return PowerEvent(ev.seq, ev.blanked,
                          None if ev.brightness == BRIGHTNESS_NONE else ev.brightness,
                          PowerReason(ev.reason))

    def events_dropped(self, events=Event.ALL):
        return self._lib.rd_events_dropped(self._handle(), a.bits(Event, events, "events"))
