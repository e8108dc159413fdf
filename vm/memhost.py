# SPDX-License-Identifier: MIT
"""The host's run of vm/session.c: build/rasterd on the mem backend, the
session's checkpoints answered with the mem backend's front page as 8-bit
RGB, as a QEMU screendump shows it."""

import os
import socket
import struct
import subprocess
import tempfile
import time

FORMAT_XRGB8888, FORMAT_RGB565 = 1, 3


def _rgb_xrgb8888(row):
    out = bytearray(len(row) // 4 * 3)
    out[0::3], out[1::3], out[2::3] = row[2::4], row[1::4], row[0::4]
    return out


def _rgb_rgb565(row):
    """As QEMU shows RGB565: each channel widened by bit replication."""
    out = bytearray(len(row) // 2 * 3)
    for i in range(0, len(row), 2):
        p = row[i] | row[i + 1] << 8
        r, g, b = p >> 11, p >> 5 & 63, p & 31
        j = 3 * (i // 2)
        out[j:j + 3] = bytes((r << 3 | r >> 2, g << 2 | g >> 4, b << 3 | b >> 2))
    return out


def read_mem(path):
    """(frames shown, (width, height, RGB bytes)) of the mem backend's front page."""
    with open(path, 'rb') as f:
        data = f.read()
    (magic, _, header_size, page_size, w, h, stride, fmt, front, _,
     frame) = struct.unpack_from('<10IQ', data)
    if magic != 0x4d445352:
        raise ValueError(path + ': not a mem backend file')
    convert = {FORMAT_XRGB8888: _rgb_xrgb8888, FORMAT_RGB565: _rgb_rgb565}[fmt]
    bpp = 4 if fmt == FORMAT_XRGB8888 else 2
    page = header_size + front * page_size
    rows = [convert(data[page + y * stride:page + y * stride + w * bpp]) for y in range(h)]
    return frame, (w, h, bytes(b''.join(rows)))


def settled(path):
    """The front page once no frame has been shown for 50 ms."""
    last = None
    while True:
        got = read_mem(path)
        if last and got[0] == last[0]:
            return got
        last = got
        time.sleep(0.05)


def run(build, session, spec):
    """({checkpoint: image}, frames shown) of the session on rasterd --backend spec."""
    tmp = tempfile.mkdtemp(prefix='rasterd-vm-')
    mem = os.path.join(tmp, 'mem')
    env = dict(os.environ, RASTERD_SOCKET=os.path.join(tmp, 'sock'))
    env.pop('DUMP_PREFIX', None)
    daemon = subprocess.Popen([os.path.join(build, 'rasterd'), '--backend',
                               f'{spec},file={mem}'], env=env)
    try:
        deadline = time.monotonic() + 10
        while not os.path.exists(env['RASTERD_SOCKET']):
            if daemon.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError('host rasterd did not start')
            time.sleep(0.01)
        ours, theirs = socket.socketpair()
        client = subprocess.Popen([session], env=env, close_fds=False,
                                  preexec_fn=lambda: os.dup2(theirs.fileno(), 3))
        theirs.close()
        dumps = {}
        for line in ours.makefile('r'):
            words = line.split()
            dumps[words[1]] = settled(mem)[1]
            ours.sendall(b'ok\n')
        if client.wait() != 0:
            raise RuntimeError('the session failed on the host')
        return dumps, settled(mem)[0]
    finally:
        daemon.terminate()
        daemon.wait()
