# SPDX-License-Identifier: MIT
"""Connection: one connection to the daemon, its lifetime, the calling of
librasterd, frames and snapshots; the other calls come from the classes it
is made of, one subject each (drawing.py, textures.py, text.py, panel.py).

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
from ._lib import library
from .constants import Caps, Format
from .drawing import Drawing
from .panel import Panel
from .records import Info
from .text import Text
from .textures import Textures


# Names of the requests since the last sync kept at most (the oldest are forgotten).
_MAX_NAMES = 4096


class Connection(Drawing, Textures, Text, Panel):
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
            path = None if socket is None else a.path(socket, "socket")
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

