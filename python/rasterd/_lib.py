# SPDX-License-Identifier: MIT
"""Loading librasterd and declaring the prototypes of its calls.

$RASTERD_LIBRARY names the file to load (a path); without it the dynamic
loader finds librasterd.so.1 as it finds any library (the ABI this
binding is written for: soname 1). The library is loaded at the first
connection, so that importing rasterd needs no library.
"""
import ctypes
import os

from . import _structs as s

SONAME = "librasterd.so.1"

_c = ctypes
_conn = ctypes.c_void_p
_int, _u32, _i32, _u64, _i64 = _c.c_int, _c.c_uint32, _c.c_int32, _c.c_uint64, _c.c_int64
_f, _d, _b, _e = _c.c_float, _c.c_double, _c.c_bool, s.c_enum
_P = ctypes.POINTER

# Every call of rasterd.h the binding uses: name, result, arguments.
PROTOTYPES = {
    "rd_connect": (_int, [_c.c_char_p, _P(_conn)]),
    "rd_connect_fd": (_int, [_int, _P(_conn)]),
    "rd_disconnect": (None, [_conn]),
    "rd_info": (_P(s.Info), [_conn]),
    "rd_fd": (_int, [_conn]),
    "rd_dispatch": (_int, [_conn]),
    "rd_flush": (_int, [_conn]),
    "rd_last_request": (_u32, [_conn]),
    "rd_set_color": (_int, [_conn, _u32]),
    "rd_set_aa": (_int, [_conn, _e, _u32]),
    "rd_set_stroke": (_int, [_conn, _f, _e, _e, _f]),
    "rd_set_fill_rule": (_int, [_conn, _e]),
    "rd_set_clip": (_int, [_conn, _i32, _i32, _u32, _u32]),
    "rd_reset_clip": (_int, [_conn]),
    "rd_clear": (_int, [_conn, _u32]),
    "rd_line_d": (_int, [_conn, _d, _d, _d, _d]),
    "rd_polyline_d": (_int, [_conn, _P(s.DPoint), _u32, _b]),
    "rd_polygon_d": (_int, [_conn, _P(s.DPoint), _P(_u32), _u32]),
    "rd_segments_d": (_int, [_conn, _P(s.DPoint), _u32]),
    "rd_polygons_d": (_int, [_conn, _P(s.DPoint), _P(_u32), _u32]),
    "rd_polyline16": (_int, [_conn, _P(s.Point16), _u32, _b]),
    "rd_polygon16": (_int, [_conn, _P(s.Point16), _P(_u32), _u32]),
    "rd_segments16": (_int, [_conn, _P(s.Point16), _u32]),
    "rd_polygons16": (_int, [_conn, _P(s.Point16), _P(_u32), _u32]),
    "rd_mesh": (_int, [_conn, _P(s.Vertex), _u32, _P(_u32), _u32, _e, _u32]),
    "rd_set_depth": (_int, [_conn, _b, _e, _b]),
    "rd_clear_depth": (_int, [_conn, _f]),
    "rd_free_buffers": (_int, [_conn, _u32]),
    "rd_set_fill_method": (_int, [_conn, _e]),
    "rd_tessellate": (_int, [_conn, _P(s.DPoint), _P(_u32), _u32, _P(_P(s.Triangle)),
                             _P(_u32), _P(s.Error)]),
    "rd_set_blend": (_int, [_conn, _e]),
    "rd_set_stencil": (_int, [_conn, _b, _e, _c.c_uint8, _c.c_uint8, _e, _e, _c.c_uint8]),
    "rd_clear_stencil": (_int, [_conn, _c.c_uint8]),
    "rd_set_mask": (_int, [_conn, _b, _b, _e]),
    "rd_clear_mask": (_int, [_conn, _c.c_uint8]),
    "rd_set_color_write": (_int, [_conn, _b]),
    "rd_accum": (_int, [_conn, _e, _f]),
    "rd_motion": (_int, [_conn, _P(s.DPoint), _P(_u32), _u32, _P(s.Motion)]),
    "rd_flood": (_int, [_conn, _i32, _i32, _e, _u32, _u32, _u32]),
    "rd_stats": (_int, [_conn, _P(s.Stats)]),
    "rd_server_info": (_int, [_conn, _P(s.ServerInfo)]),
    "rd_texture": (_int, [_conn, _u32, _u32, _u32, _e, _c.c_void_p, _u32]),
    "rd_texture_update": (_int, [_conn, _u32, _u32, _u32, _u32, _u32, _e, _c.c_void_p, _u32]),
    "rd_texture_memfd": (_int, [_conn, _u32, _u32, _u32, _e, _int, _u64, _u32]),
    "rd_texture_damage": (_int, [_conn, _u32, _u32, _u32, _u32, _u32]),
    "rd_free_texture": (_int, [_conn, _u32]),
    "rd_set_texture": (_int, [_conn, _u32, _e, _e, _e]),
    "rd_image": (_int, [_conn, _u32, _d, _d, _d, _d, _e]),
    "rd_image_quad": (_int, [_conn, _u32, _P(s.DPoint), _e]),
    "rd_rect_d": (_int, [_conn, _d, _d, _d, _d]),
    "rd_layer": (_int, [_conn, _i32, _i32, _u32, _u32, _i32, _b]),
    "rd_present": (_i64, [_conn]),
    "rd_wait_presented": (_int, [_conn, _u32, _int]),
    "rd_presented": (_u32, [_conn, _P(_u64)]),
    "rd_sync": (_int, [_conn, _P(s.Error)]),
    "rd_snapshot": (_int, [_conn, _i32, _i32, _u32, _u32, _c.c_void_p]),
    "rd_subscribe": (_int, [_conn, _u32]),
    "rd_blank": (_int, [_conn, _b]),
    "rd_set_brightness": (_int, [_conn, _u32]),
    "rd_next_input": (_int, [_conn, _P(s.Input)]),
    "rd_next_power": (_int, [_conn, _P(s.Power)]),
    "rd_events_dropped": (_u64, [_conn, _u32]),
    "rd_font_open": (_int, [_conn, _u32, _c.c_char_p, _u32]),
    "rd_font_match": (_int, [_conn, _u32, _c.c_char_p]),
    "rd_font_data": (_int, [_conn, _u32, _c.c_void_p, _c.c_size_t, _u32]),
    "rd_font_memfd": (_int, [_conn, _u32, _int, _u64, _u64, _u32]),
    "rd_font_close": (_int, [_conn, _u32]),
    "rd_text_style_default": (s.TextStyle, [_u32]),
    "rd_text": (_int, [_conn, _d, _d, _c.c_char_p, _c.c_size_t, _P(s.TextStyle)]),
    "rd_text_measure": (_int, [_conn, _d, _d, _c.c_char_p, _c.c_size_t, _P(s.TextStyle),
                               _P(s.TextExtents), _P(s.Error)]),
}

_lib = None
_free = None


def library():
    """The loaded librasterd, its prototypes declared (loaded once)."""
    global _lib, _free
    if _lib is None:
        name = os.environ.get("RASTERD_LIBRARY") or SONAME
        try:
            lib = ctypes.CDLL(name, use_errno=False)
        except OSError as e:
            raise ImportError(f"rasterd: cannot load {name} ({e}); install librasterd1 "
                              "or name the library in $RASTERD_LIBRARY") from e
        for fname, (res, args) in PROTOTYPES.items():
            fn = getattr(lib, fname)
            fn.restype = res
            fn.argtypes = args
        _free = ctypes.CDLL(None).free
        _free.restype = None
        _free.argtypes = [ctypes.c_void_p]
        _lib = lib
    return _lib


def free(ptr):
    """The C library's free(), for the arrays librasterd allocates."""
    _free(ptr)
