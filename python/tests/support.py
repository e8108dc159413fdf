# SPDX-License-Identifier: MIT
"""What the tests share: where the build is, a daemon on the mem backend,
pixels unpacked, an independent coverage oracle and a PNG reader."""
import os
import shutil
import signal
import struct
import subprocess
import tempfile
import time
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
PYTHON_DIR = os.path.dirname(HERE)
ROOT = os.path.dirname(PYTHON_DIR)
BUILD = os.environ.get("RASTERD_BUILD") or os.path.join(ROOT, "build")
RASTERD = os.path.join(BUILD, "rasterd")
RASTERCTL = os.path.join(BUILD, "rasterctl")
LIBRARY = os.environ.get("RASTERD_LIBRARY") or os.path.join(BUILD, "librasterd.so.1")
HEADER = os.path.join(ROOT, "client", "rasterd.h")

W, H = 64, 48


class Daemon:
    """rasterd on mem:WxH in a directory of its own; stop() kills it and removes the directory."""

    def __init__(self, width=W, height=H):
        self.dir = tempfile.mkdtemp(prefix="rasterd-py.")
        self.socket = os.path.join(self.dir, "sock")
        self.width, self.height = width, height
        self.proc = subprocess.Popen(
            [RASTERD, "--backend", f"mem:{width}x{height},file={self.dir}/fb",
             "--socket", self.socket, "--log-level", "error"],
            stdin=subprocess.DEVNULL)
        deadline = time.monotonic() + 10
        while not os.path.exists(self.socket):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.stop()
                raise RuntimeError("rasterd did not start")
            time.sleep(0.01)

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        shutil.rmtree(self.dir, ignore_errors=True)


def pixels(snapshot):
    """The 0xffRRGGBB values of a bytes snapshot."""
    return list(struct.unpack(f"={len(snapshot) // 4}I", snapshot))


def show(conn):
    """Present, wait for the frame on the screen, check nothing was refused."""
    conn.wait_presented(conn.present(), timeout=5)
    conn.sync()


def overlap(a0, a1, b0, b1):
    return max(0.0, min(a1, b1) - max(a0, b0))


def rect_coverage(x, y, w, h, px, py):
    """The exact area of pixel (px, py) inside the rectangle, 0 .. 1."""
    return overlap(x, x + w, px, px + 1) * overlap(y, y + h, py, py + 1)


def read_png(path):
    """(width, height, [0xffRRGGBB ...]) of an 8-bit RGB or RGBA PNG without interlace."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    at, idat, hdr = 8, b"", None
    while at < len(data):
        n, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + n]
        if kind == b"IHDR":
            hdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        at += 12 + n
    w, h, depth, ctype, _, _, interlace = hdr
    assert depth == 8 and ctype in (2, 6) and interlace == 0, hdr
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev = bytearray(stride)
    out = []
    for row in range(h):
        ftype = raw[row * (stride + 1)]
        line = bytearray(raw[row * (stride + 1) + 1:(row + 1) * (stride + 1)])
        for i in range(stride):
            left = line[i - bpp] if i >= bpp else 0
            up = prev[i]
            ul = prev[i - bpp] if i >= bpp else 0
            if ftype == 1:
                line[i] = (line[i] + left) & 0xFF
            elif ftype == 2:
                line[i] = (line[i] + up) & 0xFF
            elif ftype == 3:
                line[i] = (line[i] + (left + up) // 2) & 0xFF
            elif ftype == 4:
                p = left + up - ul
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - ul)
                pred = left if pa <= pb and pa <= pc else up if pb <= pc else ul
                line[i] = (line[i] + pred) & 0xFF
        for i in range(w):
            r, g, b = line[i * bpp:i * bpp + 3]
            out.append(0xFF000000 | r << 16 | g << 8 | b)
        prev = line
    return w, h, out
