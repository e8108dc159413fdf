# SPDX-License-Identifier: MIT
"""rasterd: draw on a display owned by the rasterd daemon, through librasterd.

    import rasterd
    with rasterd.Connection() as c:          # $RASTERD_SOCKET or the default socket
        c.clear(0xff202020)
        c.set_color((255, 160, 0))
        c.polygon([(10, 10), (200, 40), (60, 150)])
        frame = c.present()
        c.wait_presented(frame)
        c.sync()                              # raises RefusedError for a refused request

Every call goes through librasterd (rasterd.h) with ctypes; see README.md.
"""
from .connection import Connection
from .constants import (AA, AccumOp, Align, Baseline, Blend, Buffer, Cap, Caps, Direction,
                        Event, FillMethod, FillRule, Filter, FloodMode, Format, Func, Hinting,
                        Join, MaskOp, PowerReason, Refusal, StencilOp, TexelFormat, Time,
                        Topology, VertexAttr, Wrap)
from .errors import (ConnectError, ConnectionLost, DaemonOutOfMemory, FatalError, InvalidValue,
                     LibraryError, MalformedRequest, OverLimit, ProtocolError, RasterdError,
                     RefusedError, StateRefused, UnknownRequest, VersionRefused, WaitTimeout)
from .records import (Info, InputEvent, Pose, PowerEvent, ServerInfo, Stats, TextExtents,
                      TextStyle, Vertex)

__all__ = [
    "AA", "AccumOp", "Align", "Baseline", "Blend", "Buffer", "Cap", "Caps", "ConnectError",
    "Connection", "ConnectionLost", "DaemonOutOfMemory", "Direction", "Event", "FatalError",
    "FillMethod", "FillRule", "Filter", "FloodMode", "Format", "Func", "Hinting", "Info",
    "InputEvent", "InvalidValue", "Join", "LibraryError", "MalformedRequest", "MaskOp",
    "OverLimit", "Pose", "PowerEvent", "PowerReason", "ProtocolError", "RasterdError", "Refusal",
    "RefusedError", "ServerInfo", "StateRefused", "Stats", "StencilOp", "TexelFormat", "TextExtents",
    "TextStyle", "Time", "Topology", "UnknownRequest", "VersionRefused", "Vertex", "VertexAttr",
    "WaitTimeout", "Wrap",
]
