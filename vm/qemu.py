# SPDX-License-Identifier: MIT
"""Boot one QEMU/TCG guest and serve it: the guest's commands arrive on its
second serial port (one line each, one answer line each); screendumps are
taken over QMP. The guest console (ttyS0) goes to a log file."""

import json
import os
import socket
import subprocess
import time


def read_ppm(path):
    """(width, height, bytes RGB) of a binary P6 PPM with maxval 255."""
    data = open(path, 'rb').read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b'#':
            pos = data.index(b'\n', pos)
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    if fields[0] != b'P6' or fields[3] != b'255':
        raise ValueError(path + ': not an 8-bit P6 PPM')
    w, h = int(fields[1]), int(fields[2])
    return w, h, data[pos + 1:pos + 1 + 3 * w * h]


class Qmp:
    """The smallest QMP client: capabilities, then one command at a time."""

    def __init__(self, path):
        self.sock = socket.socket(socket.AF_UNIX)
        self.sock.connect(path)
        self.file = self.sock.makefile('rw')
        self._reply()
        self.execute('qmp_capabilities')

    def _reply(self):
        while True:
            msg = json.loads(self.file.readline())
            if 'event' not in msg:
                return msg

    def execute(self, cmd, **args):
        self.file.write(json.dumps({'execute': cmd, 'arguments': args}) + '\n')
        self.file.flush()
        msg = self._reply()
        if 'error' in msg:
            raise RuntimeError(f'qmp {cmd}: {msg["error"]}')
        return msg['return']


class Guest:
    """One guest run: boot(), then serve() until the guest says 'done'."""

    def __init__(self, kernel, initrd, outdir, name, display, mod, test, append=''):
        self.outdir, self.name = outdir, name
        os.makedirs(outdir, exist_ok=True)
        self.log = os.path.join(outdir, name + '.log')
        self.qmp_path = os.path.join(outdir, name + '.qmp')
        self.link_path = os.path.join(outdir, name + '.link')
        for p in (self.qmp_path, self.link_path):
            if os.path.exists(p):
                os.unlink(p)
        cmdline = (f'console=ttyS0 quiet panic=-1 vm.mod={mod} vm.test={test} '
                   f'drm_kms_helper.drm_fbdev_overalloc=200 {append}')
        self.argv = ['qemu-system-x86_64', '-accel', 'tcg', '-m', '512',
                     '-nodefaults', '-no-reboot', '-display', 'none',
                     '-kernel', kernel, '-initrd', initrd, '-append', cmdline,
                     '-qmp', f'unix:{self.qmp_path},server=on,wait=off',
                     '-serial', f'file:{self.log}',
                     '-chardev', f'socket,id=link,path={self.link_path},server=on,wait=off',
                     '-serial', 'chardev:link'] + display
        self.results, self.dumps, self.frames = [], {}, {}

    def boot(self):
        self.proc = subprocess.Popen(self.argv, stdin=subprocess.DEVNULL,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        deadline = time.monotonic() + 10
        while not (os.path.exists(self.qmp_path) and os.path.exists(self.link_path)):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError('qemu did not start: ' + self.proc.stderr.read().decode())
            time.sleep(0.01)
        self.qmp = Qmp(self.qmp_path)
        self.link = socket.socket(socket.AF_UNIX)
        self.link.connect(self.link_path)
        self.link.settimeout(1)

    def screendump(self, name, settle=1.0):
        """What the display shows once two dumps 50 ms apart agree (drivers
        with deferred I/O update the screen from a worker, a little later)."""
        path = os.path.join(self.outdir, f'{self.name}-{name}.ppm')
        deadline = time.monotonic() + settle
        last = None
        while True:
            self.qmp.execute('screendump', filename=os.path.abspath(path))
            img = read_ppm(path)
            if img == last or time.monotonic() > deadline:
                break
            last = img
            time.sleep(0.05)
        self.dumps[name] = img
        return img

    def _answer(self, words):
        if words[0] == 'dump':
            self.screendump(words[1])
        elif words[0] == 'frames':
            self.frames[words[1]] = int(words[2])
        elif words[0] == 'result':
            self.results.append((words[1] == 'ok', ' '.join(words[2:])))
        return 'ok'

    def serve(self, timeout=90, handler=None):
        """Answer the guest until 'done'; handler(guest, words) may answer first."""
        deadline = time.monotonic() + timeout
        sock = self.link
        buf = b''
        while True:
            if time.monotonic() > deadline or self.proc.poll() is not None:
                return False
            try:
                chunk = sock.recv(4096)
            except socket.timeout:
                continue
            if not chunk:
                return False
            buf += chunk
            while b'\n' in buf:
                line, buf = buf.split(b'\n', 1)
                words = line.decode(errors='replace').strip().split()
                if not words:
                    continue
                if words[0] == 'done':
                    sock.sendall(b'ok\n')
                    return True
                answer = (handler and handler(self, words)) or self._answer(words)
                sock.sendall(answer.encode() + b'\n')

    def shutdown(self):
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
