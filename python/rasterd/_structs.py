# SPDX-License-Identifier: MIT
"""ctypes mirrors of the structs of rasterd.h, field for field.

Enums are C ints (gcc gives these enums the size of an int); bool is C99
_Bool. tests/test_layout.py compiles a C program that prints every
struct's size and offsets and compares them with these.
"""
import ctypes

c_enum = ctypes.c_int

RD_MAX_ERROR_TEXT = 200
RD_MAX_INFO_TEXT = 256
RD_INPUT_NAME = 16


class Point(ctypes.Structure):
    """struct rd_point"""
    _fields_ = [("x", ctypes.c_float), ("y", ctypes.c_float)]


class DPoint(ctypes.Structure):
    """struct rd_dpoint"""
    _fields_ = [("x", ctypes.c_double), ("y", ctypes.c_double)]


class Point16(ctypes.Structure):
    """struct rd_point16"""
    _fields_ = [("x", ctypes.c_int16), ("y", ctypes.c_int16)]


class Vertex(ctypes.Structure):
    """struct rd_vertex"""
    _fields_ = [("x", ctypes.c_double), ("y", ctypes.c_double),
                ("z", ctypes.c_double), ("w", ctypes.c_double),
                ("u", ctypes.c_double), ("v", ctypes.c_double),
                ("color", ctypes.c_uint32)]


class Pose(ctypes.Structure):
    """struct rd_pose"""
    _fields_ = [("tx", ctypes.c_double), ("ty", ctypes.c_double),
                ("angle", ctypes.c_double), ("scale", ctypes.c_double)]


class Motion(ctypes.Structure):
    """struct rd_motion"""
    _fields_ = [("pivot", DPoint), ("from_", Pose), ("to", Pose),
                ("samples", ctypes.c_uint32), ("time", c_enum),
                ("seed", ctypes.c_uint32)]


class Stats(ctypes.Structure):
    """struct rd_stats"""
    _fields_ = [("width", ctypes.c_uint32), ("height", ctypes.c_uint32),
                ("textures", ctypes.c_uint32),
                ("pixels", ctypes.c_uint64), ("depth", ctypes.c_uint64),
                ("stencil", ctypes.c_uint64), ("mask", ctypes.c_uint64),
                ("accum", ctypes.c_uint64), ("texture_bytes", ctypes.c_uint64),
                ("total", ctypes.c_uint64), ("limit", ctypes.c_uint64)]


class ServerInfo(ctypes.Structure):
    """struct rd_server_info"""
    _fields_ = [(name, ctypes.c_char * (RD_MAX_INFO_TEXT + 1))
                for name in ("version", "backend", "backends")]


class Triangle(ctypes.Structure):
    """struct rd_triangle"""
    _fields_ = [("a", DPoint), ("b", DPoint), ("c", DPoint)]


class Info(ctypes.Structure):
    """struct rd_info"""
    _fields_ = [(name, ctypes.c_uint32) for name in (
        "version", "width", "height", "format", "caps", "max_message",
        "max_points", "max_contours", "max_clients", "max_client_memory")]


class Error(ctypes.Structure):
    """struct rd_error"""
    _fields_ = [("request", ctypes.c_uint32), ("code", ctypes.c_uint32),
                ("message", ctypes.c_char * (RD_MAX_ERROR_TEXT + 1))]


class Input(ctypes.Structure):
    """struct rd_input"""
    _fields_ = [("seq", ctypes.c_uint64), ("button", ctypes.c_uint32),
                ("pressed", ctypes.c_bool), ("time_ns", ctypes.c_uint64),
                ("name", ctypes.c_char * RD_INPUT_NAME)]


class Power(ctypes.Structure):
    """struct rd_power"""
    _fields_ = [("seq", ctypes.c_uint64), ("blanked", ctypes.c_bool),
                ("brightness", ctypes.c_int32), ("reason", c_enum)]


class TextStyle(ctypes.Structure):
    """struct rd_text_style"""
    _fields_ = [("font", ctypes.c_uint32), ("fallback", ctypes.c_uint32),
                ("size", ctypes.c_double), ("m", ctypes.c_double * 4),
                ("align", c_enum), ("baseline", c_enum),
                ("direction", c_enum), ("hinting", c_enum),
                ("language", ctypes.c_char_p)]


class TextExtents(ctypes.Structure):
    """struct rd_text_extents"""
    _fields_ = [(name, ctypes.c_double) for name in (
        "advance_x", "advance_y", "ink_x0", "ink_y0", "ink_x1", "ink_y1",
        "ascent", "descent", "line_gap")] + [("glyphs", ctypes.c_uint32)]


# C name of each mirror, for the layout test: struct rd_NAME.
C_NAMES = {
    Point: "rd_point", DPoint: "rd_dpoint", Point16: "rd_point16", Vertex: "rd_vertex", Pose: "rd_pose",
    Motion: "rd_motion", Stats: "rd_stats", ServerInfo: "rd_server_info", Triangle: "rd_triangle", Info: "rd_info",
    Error: "rd_error", Input: "rd_input", Power: "rd_power",
    TextStyle: "rd_text_style", TextExtents: "rd_text_extents",
}
