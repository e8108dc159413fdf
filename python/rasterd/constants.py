# SPDX-License-Identifier: MIT
"""The enums and bit sets of rasterd.h, as Python enums.

Members are named as in rasterd.h without the prefix (RD_AA_EXACT is
AA.EXACT). Every call that takes one also accepts its name as a string,
case-insensitive with '-' for '_' ("even-odd", "src_over"), or its number.
"""
import enum


class Format(enum.IntEnum):
    XRGB8888 = 1
    ARGB8888 = 2
    RGB565 = 3
    RGB888 = 4
    XBGR8888 = 5
    BGR565 = 6


class AA(enum.IntEnum):
    NONE = 0
    EXACT = 1
    GRID2 = 2
    GRID4 = 3
    GRID8 = 4
    GRID16 = 5
    JITTER = 6
    STOCHASTIC = 7
    ADAPTIVE = 8


class FillRule(enum.IntEnum):
    NONZERO = 0
    EVEN_ODD = 1


class Cap(enum.IntEnum):
    BUTT = 0
    ROUND = 1
    SQUARE = 2


class Join(enum.IntEnum):
    MITER = 0
    ROUND = 1
    BEVEL = 2


class Refusal(enum.IntEnum):
    OPCODE = 1
    SIZE = 2
    VALUE = 3
    LIMIT = 4
    VERSION = 5
    STATE = 6
    NO_MEMORY = 7


class Caps(enum.IntFlag):
    LAYERS = 1 << 0
    SNAPSHOT = 1 << 1
    MESH = 1 << 2
    TESSELLATE = 1 << 3
    TEXTURE = 1 << 4
    BLEND = 1 << 5
    BUFFERS = 1 << 6
    PANEL = 1 << 7
    TEXT = 1 << 8
    SERVER_INFO = 1 << 9
    I16 = 1 << 10


class VertexAttr(enum.IntFlag):
    COLOR = 1 << 0
    Z = 1 << 1
    W = 1 << 2
    UV = 1 << 3


class Topology(enum.IntEnum):
    TRIANGLES = 0
    TRIANGLE_STRIP = 1
    TRIANGLE_FAN = 2


class Func(enum.IntEnum):
    """enum rd_depth_func and enum rd_stencil_func, numbered alike."""
    NEVER = 0
    LESS = 1
    LEQUAL = 2
    EQUAL = 3
    GREATER = 4
    GEQUAL = 5
    NOTEQUAL = 6
    ALWAYS = 7


class FillMethod(enum.IntEnum):
    SCANLINE = 0
    TESSELLATE = 1


class TexelFormat(enum.IntEnum):
    ARGB8888 = 1
    ARGB8888_PREMUL = 2
    RGB565 = 3
    A8 = 4


# Bytes of one texel of each format.
TEXEL_BYTES = {TexelFormat.ARGB8888: 4, TexelFormat.ARGB8888_PREMUL: 4,
               TexelFormat.RGB565: 2, TexelFormat.A8: 1}


class Filter(enum.IntEnum):
    NEAREST = 0
    BILINEAR = 1
    TRILINEAR = 2


class Wrap(enum.IntEnum):
    CLAMP = 0
    REPEAT = 1
    MIRROR = 2


class Blend(enum.IntEnum):
    SRC_OVER = 0
    SRC = 1
    ADD = 2
    MULTIPLY = 3
    SCREEN = 4
    DST_OUT = 5


class Buffer(enum.IntFlag):
    DEPTH = 1 << 0
    STENCIL = 1 << 1
    MASK = 1 << 2
    ACCUM = 1 << 3
    ALL = 0xF


class StencilOp(enum.IntEnum):
    KEEP = 0
    ZERO = 1
    REPLACE = 2
    INCR = 3
    DECR = 4
    INCR_WRAP = 5
    DECR_WRAP = 6
    INVERT = 7


class MaskOp(enum.IntEnum):
    REPLACE = 0
    INTERSECT = 1
    UNION = 2
    SUBTRACT = 3


class AccumOp(enum.IntEnum):
    LOAD = 0
    ACCUM = 1
    MULT = 2
    ADD = 3
    RETURN = 4


class Time(enum.IntEnum):
    REGULAR = 0
    JITTER = 1
    STOCHASTIC = 2


class FloodMode(enum.IntEnum):
    SEED = 0
    BOUNDARY = 1


class Event(enum.IntFlag):
    INPUT = 1 << 0
    POWER = 1 << 1
    ALL = 0x3


class PowerReason(enum.IntEnum):
    REQUEST = 0
    IDLE = 1
    WAKE = 2


class Align(enum.IntEnum):
    START = 0
    CENTER = 1
    END = 2
    LEFT = 3
    RIGHT = 4


class Baseline(enum.IntEnum):
    ALPHABETIC = 0
    TOP = 1
    MIDDLE = 2
    BOTTOM = 3


class Direction(enum.IntEnum):
    AUTO = 0
    LTR = 1
    RTL = 2


class Hinting(enum.IntEnum):
    NONE = 0
    LIGHT = 1


# Limits of rasterd.h.
MAX_ERROR_TEXT = 200
MAX_INFO_TEXT = 256
DEFAULT_SOCKET = "/run/rasterd/rasterd.sock"
CONNECT_TIMEOUT_MS = 5000
EVENT_QUEUE = 256
BRIGHTNESS_NONE = -1
MAX_FONT_NAME = 1024
MAX_FONT_BYTES = 64 << 20
MAX_TEXT = 64 << 10
MAX_TEXT_SIZE = 4096.0
MAX_TEXTURE_SIDE = 16384
