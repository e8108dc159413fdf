# SPDX-License-Identifier: MIT
"""The plain records the calls take and give: what the daemon reports
(Info, Stats, ServerInfo, TextExtents, InputEvent, PowerEvent) and what a drawing call
is given beyond numbers (Vertex, Pose, TextStyle)."""
from typing import NamedTuple, Optional, Tuple

from .constants import Align, Baseline, Caps, Direction, Format, Hinting, PowerReason


class Info(NamedTuple):
    """The display and limits of the handshake (struct rd_info)."""
    version: int
    width: int
    height: int
    format: Format
    caps: Caps
    max_message: int
    max_points: int
    max_contours: int
    max_clients: int
    max_client_memory: int


class Stats(NamedTuple):
    """The memory of the connection's layer (struct rd_stats), bytes but width, height, textures."""
    width: int
    height: int
    textures: int
    pixels: int
    depth: int
    stencil: int
    mask: int
    accum: int
    texture_bytes: int
    total: int
    limit: int


class ServerInfo(NamedTuple):
    """What the daemon says of itself (struct rd_server_info)."""
    version: str
    backend: str           # the backend it drives, as its --backend spec said it
    backends: Tuple[str, ...]  # the backends built into it


class TextExtents(NamedTuple):
    """What a line of text covers (struct rd_text_extents), layer pixels."""
    advance_x: float
    advance_y: float
    ink_x0: float
    ink_y0: float
    ink_x1: float
    ink_y1: float
    ascent: float
    descent: float
    line_gap: float
    glyphs: int


class InputEvent(NamedTuple):
    """A panel button's change (struct rd_input)."""
    seq: int
    button: int
    pressed: bool
    time_ns: int
    name: str


class PowerEvent(NamedTuple):
    """The display's power state after a change (struct rd_power); brightness None without a backlight."""
    seq: int
    blanked: bool
    brightness: Optional[int]
    reason: PowerReason


class Vertex(NamedTuple):
    """A mesh vertex. The attributes left None are not sent; a mesh's
    vertices must all set the same ones (color 0xAARRGGBB or a tuple)."""
    x: float
    y: float
    color: object = None
    z: Optional[float] = None
    w: Optional[float] = None
    uv: Optional[Tuple[float, float]] = None


class Pose(NamedTuple):
    """Where a moving shape is at one instant (struct rd_pose)."""
    tx: float = 0.0
    ty: float = 0.0
    angle: float = 0.0
    scale: float = 1.0


class TextStyle(NamedTuple):
    """How a line of text is set (struct rd_text_style); matrix is (xx, xy, yx, yy)."""
    font: int
    fallback: int = 0
    size: float = 16.0
    matrix: Tuple[float, float, float, float] = (1.0, 0.0, 0.0, 1.0)
    align: Align = Align.START
    baseline: Baseline = Baseline.ALPHABETIC
    direction: Direction = Direction.AUTO
    hinting: Hinting = Hinting.NONE
    language: Optional[str] = None
