# SPDX-License-Identifier: MIT
"""The ctypes mirrors match rasterd.h: a C program compiled against the
header prints every struct's size and fields' offsets and every enum
member's and constant's value, which must equal what the package declares;
and every call the header exports is bound (or named here as left out)."""
import ctypes
import os
import re
import subprocess

import pytest

import rasterd
from rasterd import _lib, _structs, constants
import support

# enum rd_NAME of rasterd.h: the Python enum and the prefix of its members' C names.
ENUMS = {
    "rd_format": (constants.Format, "RD_FORMAT_"), "rd_aa": (constants.AA, "RD_AA_"),
    "rd_fill_rule": (constants.FillRule, "RD_FILL_"), "rd_cap": (constants.Cap, "RD_CAP_"),
    "rd_join": (constants.Join, "RD_JOIN_"), "rd_refusal": (constants.Refusal, "RD_REFUSED_"),
    "rd_topology": (constants.Topology, "RD_"), "rd_depth_func": (constants.Func, "RD_DEPTH_"),
    "rd_stencil_func": (constants.Func, "RD_STENCIL_"),
    "rd_fill_method": (constants.FillMethod, "RD_METHOD_"),
    "rd_texel_format": (constants.TexelFormat, "RD_TEXEL_"),
    "rd_filter": (constants.Filter, "RD_FILTER_"), "rd_wrap": (constants.Wrap, "RD_WRAP_"),
    "rd_blend": (constants.Blend, "RD_BLEND_"), "rd_stencil_op": (constants.StencilOp, "RD_STENCIL_"),
    "rd_mask_op": (constants.MaskOp, "RD_MASK_"), "rd_accum_op": (constants.AccumOp, "RD_ACCUM_"),
    "rd_time": (constants.Time, "RD_TIME_"), "rd_flood_mode": (constants.FloodMode, "RD_FLOOD_"),
    "rd_power_reason": (constants.PowerReason, "RD_POWER_"),
    "rd_text_align": (constants.Align, "RD_ALIGN_"),
    "rd_text_baseline": (constants.Baseline, "RD_BASELINE_"),
    "rd_text_direction": (constants.Direction, "RD_DIR_"),
    "rd_text_hinting": (constants.Hinting, "RD_HINT_"),
}
# The #define bit sets, whose members all have a C name PREFIX + name.
FLAGS = [(constants.Caps, "RD_CAPS_"), (constants.VertexAttr, "RD_VERTEX_"),
         (constants.Buffer, "RD_BUFFER_"), (constants.Event, "RD_EVENT_")]
# The other constants: Python name, C name.
VALUES = {"MAX_ERROR_TEXT": "RD_MAX_ERROR_TEXT", "CONNECT_TIMEOUT_MS": "RD_CONNECT_TIMEOUT_MS",
          "EVENT_QUEUE": "RD_EVENT_QUEUE", "BRIGHTNESS_NONE": "RD_BRIGHTNESS_NONE",
          "MAX_FONT_NAME": "RD_MAX_FONT_NAME", "MAX_FONT_BYTES": "RD_MAX_FONT_BYTES",
          "MAX_TEXT": "RD_MAX_TEXT", "MAX_INFO_TEXT": "RD_MAX_INFO_TEXT"}
# Exported calls deliberately left out: the float32 twins of the _d calls,
# which the binding uses for every coordinate (Python's floats are doubles).
UNBOUND = {"rd_line", "rd_polyline", "rd_polygon", "rd_segments", "rd_polygons", "rd_rect"}


def header():
    with open(support.HEADER) as f:
        return re.sub(r"/\*.*?\*/", "", f.read(), flags=re.S)


def c_program():
    lines = ["#include <stddef.h>", "#include <stdio.h>", '#include "rasterd.h"',
             "int main(void) {"]
    for cls, name in _structs.C_NAMES.items():
        lines.append(f'printf("size {name} %zu\\n", sizeof(struct {name}));')
        for field, _ in cls._fields_:
            f = field.rstrip("_")
            lines.append(f'printf("offset {name}.{f} %zu\\n", offsetof(struct {name}, {f}));')
    for cenum, (cls, prefix) in ENUMS.items():
        lines.append(f'printf("size enum {cenum} %zu\\n", sizeof(enum {cenum}));')
        for m in cls:
            lines.append(f'printf("value {prefix}{m.name} %lld\\n", (long long){prefix}{m.name});')
    for cls, prefix in FLAGS:
        for m in cls:
            lines.append(f'printf("value {prefix}{m.name} %lld\\n", (long long){prefix}{m.name});')
    for cname in VALUES.values():
        lines.append(f'printf("value {cname} %lld\\n", (long long){cname});')
    lines.append('printf("socket %s\\n", RD_DEFAULT_SOCKET);')
    lines.append('printf("textsize %.17g\\n", RD_MAX_TEXT_SIZE);')
    lines.append("return 0; }")
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def c_facts(tmp_path_factory):
    d = tmp_path_factory.mktemp("layout")
    src, exe = d / "layout.c", d / "layout"
    src.write_text(c_program())
    cc = os.environ.get("CC") or "cc"
    subprocess.run([cc, "-std=c11", "-Wall", "-Werror", "-I", os.path.dirname(support.HEADER),
                    "-o", str(exe), str(src)], check=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    facts = {}
    for line in out.splitlines():
        key, value = line.rsplit(" ", 1)
        facts[key] = value
    return facts


def test_struct_sizes_and_offsets(c_facts):
    for cls, name in _structs.C_NAMES.items():
        assert ctypes.sizeof(cls) == int(c_facts[f"size {name}"]), name
        for field, _ in cls._fields_:
            got = getattr(cls, field).offset
            assert got == int(c_facts[f"offset {name}.{field.rstrip('_')}"]), f"{name}.{field}"


def test_enum_values(c_facts):
    for cenum, (cls, prefix) in ENUMS.items():
        assert int(c_facts[f"size enum {cenum}"]) == ctypes.sizeof(_structs.c_enum), cenum
        for m in cls:
            assert int(c_facts[f"value {prefix}{m.name}"]) == m.value, f"{prefix}{m.name}"
    for cls, prefix in FLAGS:
        for m in cls:
            assert int(c_facts[f"value {prefix}{m.name}"]) == m.value, f"{prefix}{m.name}"
    for py, cname in VALUES.items():
        assert int(c_facts[f"value {cname}"]) == getattr(constants, py), cname
    assert c_facts["socket"] == constants.DEFAULT_SOCKET
    assert float(c_facts["textsize"]) == constants.MAX_TEXT_SIZE


def test_every_enum_member_of_the_header_is_mirrored():
    """A member added to an enum of rasterd.h (or a new enum) fails here."""
    for cenum, body in re.findall(r"enum\s+(rd_\w+)\s*\{(.*?)\}", header(), flags=re.S):
        assert cenum in ENUMS, f"enum {cenum} is not mirrored"
        cls, prefix = ENUMS[cenum]
        for item in body.split(","):
            name = item.split("=")[0].strip()
            if name:
                assert name.startswith(prefix) and name[len(prefix):] in cls.__members__, name


def test_every_struct_of_the_header_is_mirrored():
    mirrored = set(_structs.C_NAMES.values())
    for name in re.findall(r"^struct\s+(rd_\w+)\s*\{", header(), flags=re.M):
        assert name in mirrored, f"struct {name} is not mirrored"


def test_every_exported_call_is_bound():
    exported = set(re.findall(r"RD_EXPORT[^;(]*?\b(rd_\w+)\s*\(", header()))
    assert len(exported) > 60
    assert exported - UNBOUND == set(_lib.PROTOTYPES), \
        (exported - UNBOUND) ^ set(_lib.PROTOTYPES)
    lib = _lib.library()
    for name in exported:
        assert hasattr(lib, name), name


def test_text_style_defaults_are_the_librarys():
    c = _lib.library().rd_text_style_default(7)
    py = rasterd.TextStyle(7)
    assert (c.font, c.fallback, c.size, list(c.m)) == (py.font, py.fallback, py.size,
                                                       list(py.matrix))
    assert (c.align, c.baseline, c.direction, c.hinting) == (py.align, py.baseline,
                                                             py.direction, py.hinting)
    assert c.language is None and py.language is None
