# SPDX-License-Identifier: MIT
"""Checking and converting the arguments of the calls before C sees them.

Wrong types raise TypeError, wrong values ValueError, each naming the
argument; nothing reaches librasterd until every argument has passed.
"""
import ctypes
import math
import numbers
import os

from . import _structs as s

U8_MAX = 0xFF
FLOAT32_MAX = 3.4028234663852886e38
U32_MAX = 0xFFFFFFFF
I32_MIN, I32_MAX = -(1 << 31), (1 << 31) - 1


def integer(value, what, lo=0, hi=U32_MAX):
    """An int (not a bool) in lo .. hi."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{what} must be an int, not {type(value).__name__}")
    value = int(value)
    if not lo <= value <= hi:
        raise ValueError(f"{what} must be in {lo} .. {hi}, not {value}")
    return value


def real(value, what, finite=True):
    """A finite float from an int or float (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{what} must be a number, not {type(value).__name__}")
    value = float(value)
    if finite and not math.isfinite(value):
        raise ValueError(f"{what} must be finite, not {value}")
    return value


def flag(value, what):
    if not isinstance(value, bool):
        raise TypeError(f"{what} must be True or False, not {type(value).__name__}")
    return value


def color(value, what="color"):
    """0xAARRGGBB from an int or an (r, g, b[, a]) tuple of 0 .. 255 ints."""
    if isinstance(value, tuple):
        if len(value) not in (3, 4):
            raise ValueError(f"{what} must be (r, g, b) or (r, g, b, a), not {len(value)} values")
        ch = [integer(v, f"{what}[{i}]", 0, U8_MAX) for i, v in enumerate(value)]
        a = ch[3] if len(ch) == 4 else 0xFF
        return a << 24 | ch[0] << 16 | ch[1] << 8 | ch[2]
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{what} must be an int 0xAARRGGBB or an (r, g, b[, a]) tuple, "
                        f"not {type(value).__name__}")
    return integer(value, what, 0, U32_MAX)


def choice(cls, value, what):
    """A member of enum cls from a member, its name (any case, '-' for '_') or its number."""
    if isinstance(value, cls):
        return value
    valid = ", ".join(m.name.lower().replace("_", "-") for m in cls)
    if isinstance(value, str):
        try:
            return cls[value.upper().replace("-", "_")]
        except KeyError:
            raise ValueError(f"unknown {what} {value!r}; valid: {valid}") from None
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{what} must be a {cls.__name__} or its name, not {type(value).__name__}")
    try:
        return cls(int(value))
    except ValueError:
        raise ValueError(f"unknown {what} {value}; valid: {valid}") from None


def bits(cls, value, what):
    """A set of cls flags from a flag, an int of them, or an iterable of flags or names."""
    if isinstance(value, str):
        value = [value]
    if isinstance(value, numbers.Integral):
        known = 0
        for m in cls:
            known |= int(m)
        v = integer(value, what)
        if v & ~known:
            raise ValueError(f"{what} has bits past {int(known):#x}: {v:#x}")
        return v
    if not hasattr(value, "__iter__"):
        raise TypeError(f"{what} must be {cls.__name__} flags, an int or names, "
                        f"not {type(value).__name__}")
    out = 0
    for item in value:
        out |= choice(cls, item, what)
    return int(out)


def float32(value, what, lo=-FLOAT32_MAX):
    """A finite number float32 holds (rounded), at least lo."""
    v = real(value, what)
    if not lo <= v <= FLOAT32_MAX:
        raise ValueError(f"{what} must be in {lo:g} .. {FLOAT32_MAX:g}, not {v}")
    return v


def path(value, what):
    """A file path as bytes without NUL, from str, bytes or a PathLike."""
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if isinstance(value, str):
        value = os.fsencode(value)
    if not isinstance(value, bytes):
        raise TypeError(f"{what} must be a str, bytes or path, not {type(value).__name__}")
    if b"\0" in value:
        raise ValueError(f"{what} must not hold a NUL byte")
    return value


def _numpy():
    """numpy when it is importable (and already imported by someone), else None."""
    import sys
    return sys.modules.get("numpy")


def points(pts, what="points"):
    """A ctypes array of struct rd_dpoint from (x, y) pairs or an (N, 2) numpy array."""
    np = _numpy()
    if np is not None and isinstance(pts, np.ndarray):
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise ValueError(f"{what} must have the shape (N, 2), not {pts.shape}")
        if not np.issubdtype(pts.dtype, np.number) or np.issubdtype(pts.dtype, np.complexfloating):
            raise TypeError(f"{what} must hold real numbers, not {pts.dtype}")
        a = np.ascontiguousarray(pts, dtype=np.float64)
        if not np.isfinite(a).all():
            raise ValueError(f"{what} must be finite")
        arr = (s.DPoint * len(a))()
        ctypes.memmove(arr, a.ctypes.data, a.nbytes)
        return arr
    if isinstance(pts, (str, bytes)) or not hasattr(pts, "__len__"):
        raise TypeError(f"{what} must be a sequence of (x, y) pairs, not {type(pts).__name__}")
    arr = (s.DPoint * len(pts))()
    for i, p in enumerate(pts):
        try:
            x, y = p
        except (TypeError, ValueError):
            raise TypeError(f"{what}[{i}] must be an (x, y) pair, not {p!r}") from None
        arr[i].x = real(x, f"{what}[{i}].x")
        arr[i].y = real(y, f"{what}[{i}].y")
    return arr


def narrow16(pts):
    """The struct rd_dpoint array pts as struct rd_point16, or None unless every
    value is a whole number within int16's range (then drawn as the same)."""
    out = (s.Point16 * len(pts))()
    for i, p in enumerate(pts):
        x, y = p.x, p.y
        if not (-32768 <= x <= 32767 and -32768 <= y <= 32767 and x == int(x) and y == int(y)):
            return None
        out[i].x, out[i].y = int(x), int(y)
    return out


def contours(cs, what="contours"):
    """All the points of a list of contours, and the count of each: (points, counts, n)."""
    if isinstance(cs, (str, bytes)) or not hasattr(cs, "__len__"):
        raise TypeError(f"{what} must be a sequence of contours, not {type(cs).__name__}")
    parts = [points(c, f"{what}[{i}]") for i, c in enumerate(cs)]
    counts = (ctypes.c_uint32 * len(parts))(*[len(p) for p in parts])
    total = sum(counts)
    pts = (s.DPoint * total)()
    at = 0
    for p in parts:
        ctypes.memmove(ctypes.byref(pts, at * ctypes.sizeof(s.DPoint)), p, ctypes.sizeof(p))
        at += len(p)
    return pts, counts, len(parts)


def readable(data, what):
    """(pointer, keep, nbytes) of a bytes-like or buffer-protocol object, C-contiguous.

    A writable buffer is passed where it lies (keep holds its export for
    the call); a read-only one as bytes (copied unless it is bytes).
    """
    try:
        mv = memoryview(data)
    except TypeError:
        raise TypeError(f"{what} must be bytes or support the buffer protocol, "
                        f"not {type(data).__name__}") from None
    if not mv.c_contiguous:
        raise ValueError(f"{what} must be C-contiguous")
    n = mv.nbytes
    if mv.readonly:
        b = data if isinstance(data, bytes) else mv.tobytes()
        return ctypes.cast(ctypes.c_char_p(b), ctypes.c_void_p), b, n
    if n == 0:
        return None, None, 0
    keep = (ctypes.c_char * n).from_buffer(mv.cast("B"))
    return ctypes.cast(keep, ctypes.c_void_p), keep, n
