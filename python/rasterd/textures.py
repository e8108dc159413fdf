# SPDX-License-Identifier: MIT
"""Textures of a Connection: made from bytes, buffers, arrays or a memfd, updated,
damaged, freed, used by meshes and drawn as images."""
from . import _args as a
from .constants import Filter, MAX_TEXTURE_SIDE, TEXEL_BYTES, TexelFormat, Wrap


def _side(value, what):
    """A texture side, 1 .. 16384 texels."""
    return a.integer(value, what, 1, MAX_TEXTURE_SIDE)


class Textures:
    """The texture methods of Connection (which supplies _call and _sizes)."""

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

