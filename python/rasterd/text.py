# SPDX-License-Identifier: MIT
"""Fonts and text of a Connection: fonts by path, pattern, bytes or memfd; text
drawn and measured."""
import ctypes
import os

from . import _args as a
from . import _structs as s
from .constants import (Align, Baseline, Direction, Hinting, MAX_FONT_BYTES, MAX_FONT_NAME,
                        MAX_TEXT)
from .records import TextExtents, TextStyle


class Text:
    """The font and text methods of Connection (which supplies _call and _round_trip)."""

    def font_open(self, id, path, index=0):
        """Open font id from a file the daemon reads (an absolute path)."""
        p = a.path(path, "path")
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

