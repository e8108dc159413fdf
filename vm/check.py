#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The VM suite: boot guests on real kernel display drivers, let the guest
scripts run rasterd on them, and compare the host's screendumps with the
mem backend's rendering of the same scenes. Prints ok/not ok per check and
'N passed, N failed'.
usage: vm/check.py BUILD_DIR KERNEL INITRD [SCENARIO]"""

import os
import re
import struct
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gpiocheck  # noqa: E402
import memhost  # noqa: E402
import qemu  # noqa: E402

VIRTIO = ['-vga', 'none', '-device', 'virtio-gpu-pci,xres=640,yres=480']
CIRRUS = ['-vga', 'cirrus']


# A scenario whose only failures are time bounds runs again, this many tries in all.
TIME_TRIES = 3


class Report:
    """The checks of a scenario's try are kept until it ends: a try whose
    only failures are time bounds (check_time: a guest that the loaded host
    stalled misses them) is told as such and dropped while tries remain."""

    def __init__(self):
        self.passed = self.failed = 0
        self.tried = []  # this try's (ok, a time bound, line)

    def check(self, ok, name, why='', timed=False):
        line = f'ok - {name}' if ok else f'not ok - {name}' + (f': {why}' if why else '')
        self.tried.append((bool(ok), timed, line))

    def check_time(self, ok, name, why=''):
        self.check(ok, name, why, timed=True)

    def only_time_missed(self):
        missed = [timed for ok, timed, _ in self.tried if not ok]
        return bool(missed) and all(missed)

    def drop(self, name, attempt):
        print(f'# {name}: a time bound missed in try {attempt} of {TIME_TRIES}, so once more')
        for ok, _, line in self.tried:
            if not ok:
                print(f'#   {line}')
        self.tried = []
        sys.stdout.flush()

    def tell(self):
        for ok, _, line in self.tried:
            self.passed += ok
            self.failed += not ok
            print(line)
        self.tried = []
        sys.stdout.flush()


def max_error(dump, expected):
    """Largest per-channel difference, or None when the sizes differ."""
    (w, h, a), (ew, eh, b) = dump, expected
    if (w, h) != (ew, eh):
        return None
    return max(abs(x - y) for x, y in zip(a, b)) if a else 0


def probe_pattern(w, h):
    out = bytearray(3 * w * h)
    for y in range(h):
        for x in range(w):
            i = 3 * (y * w + x)
            out[i:i + 3] = bytes(((7 * x) & 255, (5 * y) & 255, (3 * (x + y)) & 255))
    return (w, h, bytes(out))


def run_guest(rep, args, name, display, mod, test, append='', handler=None, timeout=90):
    g = qemu.Guest(args.kernel, args.initrd, args.out, name, display, mod, test, append)
    t0 = time.monotonic()
    g.boot()
    done = g.serve(timeout=timeout, handler=handler)
    g.shutdown()
    rep.check(done, f'{name}: guest ran to the end ({time.monotonic() - t0:.1f} s)',
              'see ' + g.log)
    for ok, what in g.results:
        rep.check(ok, f'{name}: {what}', 'see ' + g.log)
    return g


def scenario_probe(rep, args):
    """The harness sees what the guest wrote into /dev/fb0."""
    g = run_guest(rep, args, 'probe', VIRTIO, 'virtio_gpu', 'probe')
    dump = g.dumps.get('probe-fb')
    err = dump and max_error(dump, probe_pattern(dump[0], dump[1]))
    rep.check(err == 0, 'probe: screendump equals the pattern written to /dev/fb0',
              f'max error {err}')


# vm/present.c's frames: the probe pattern, then these rectangles one by one.
PRESENT_RECTS = [((10, 10, 60, 40), (255, 0, 0)),
                 ((200, 100, 260, 141), (0, 255, 0)),
                 ((33, 21, 97, 80), (0x20, 0x40, 0xc0))]


def fill_rect(img, rect, rgb):
    w, h, px = img
    px = bytearray(px)
    x0, y0, x1, y1 = rect
    for y in range(y0, y1):
        px[3 * (y * w + x0):3 * (y * w + x1)] = bytes(rgb) * (x1 - x0)
    return (w, h, bytes(px))


# vm/present.c's rectangle presented while the display is blanked.
PRESENT_DARK_RECT = ((300, 200, 380, 260), (255, 255, 0))


def dark_fraction(dump):
    """The share of a dump's pixels that are black."""
    w, h, px = dump
    return sum(1 for i in range(0, len(px), 3) if px[i:i + 3] == b'\0\0\0') / (w * h)


def check_blank(rep, g, spec, frame, tol, blanks):
    """Blanked, the display is dark, also after a present; unblanked it shows that present.
    A driver that cannot blank (cirrus: its CRTC has no disable) goes on showing the frame
    it had, or with one page the one presented while blanked."""
    expected = fill_rect(frame, *PRESENT_DARK_RECT)
    for name, shows in (('blanked', [frame]), ('blanked-frame', [frame, expected])):
        dump = g.dumps.get(name)
        if blanks:
            dark = dump and dark_fraction(dump)
            rep.check(dark is not None and dark >= 0.9,
                      f'{g.name}: {spec}: {name}: the display is dark (black share {dark})')
        else:
            errs = [max_error(dump, img) if dump else None for img in shows]
            rep.check(any(e is not None and e <= tol for e in errs),
                      f'{g.name}: {spec}: {name}: the driver cannot blank, a frame presented '
                      f'stays (max errors {errs}, allowed {tol})')
    dump = g.dumps.get('unblanked')
    err = max_error(dump, expected) if dump else None
    rep.check(err is not None and err <= tol,
              f'{g.name}: {spec}: unblanked, the frame presented while blanked is on screen '
              f'(max error {err}, allowed {tol})')


def check_present(rep, g, spec, tol, blanks):
    """The full frame and each incremental present landed, within tol."""
    dump = g.dumps.get('created')
    if not dump:
        rep.check(False, f'{g.name}: {spec}: screendumps taken')
        return
    expected = probe_pattern(dump[0], dump[1])
    steps = [('full', expected)]
    for i, (rect, rgb) in enumerate(PRESENT_RECTS):
        expected = fill_rect(expected, rect, rgb)
        steps.append((f'rect{i + 1}', expected))
    for name, img in steps:
        err = max_error(g.dumps[name], img) if name in g.dumps else None
        rep.check(err is not None and err <= tol,
                  f'{g.name}: {spec}: {name} on screen (max error {err}, allowed {tol})')
    check_blank(rep, g, spec, expected, tol, blanks)
    before, after = g.dumps.get(spec + '-before'), g.dumps.get(spec + '-after')
    rep.check(before is not None and before == after,
              f'{g.name}: {spec}: the console is back on screen after exit')


def scenario_present(rep, args, name, display, mod, specs, tol, append='', blanks=True):
    """Backends driven directly: both buffers receive what they missed."""
    for spec in specs:
        tag = re.sub('[^a-z0-9]+', '-', spec).strip('-')
        g = run_guest(rep, args, f'{name}-{tag}', display, mod, 'present',
                      f'vm.args={spec} {append}')
        check_present(rep, g, spec, tol, blanks)


# Checkpoints of vm/session.c that must show exactly an earlier one.
SAME = {'unpresented': ('scene', 'drawing not yet presented stays off the screen'),
        'after-kill': ('small3', 'a client killed mid-frame leaves the last frame')}


def scenario_daemon(rep, args, name, display, mod, specs, memspec, fbdev_pages, append=''):
    """rasterd on real drivers shows what it shows on the mem backend;
    fbdev_pages is how its log must say fbdev buffers the frames."""
    g = run_guest(rep, args, name, display, mod, 'daemon',
                  f'vm.args={"+".join(specs)} {append}')
    with open(g.log, errors='replace') as f:
        started = [line for line in f if 'fbdev backend: /dev/fb0' in line]
    rep.check(len(started) == 1 and fbdev_pages in started[0], f'{name}: fbdev: {fbdev_pages}',
              repr(started))
    expected, frames = memhost.run(args.build, os.path.join(args.build, 'vm', 'session'),
                                   memspec)
    for spec in specs:
        b = spec.split(':')[0]
        got = {label: g.dumps.get(f'{b}-{label}') for label in expected}
        for label, img in expected.items():
            what = 'the mem backend\'s frame'
            if label == 'start' and b == 'fbdev':
                img, what = g.dumps.get(f'{b}-console'), 'the console left as it was'
            err = max_error(got[label], img) if got[label] and img else None
            rep.check(err == 0, f'{name}: {b}: {label} shows {what}', f'max error {err}')
        for label, (earlier, what) in SAME.items():
            rep.check(got[label] is not None and got[label] == got[earlier],
                      f'{name}: {b}: {what}')
        rep.check(g.frames.get(b) == frames,
                  f'{name}: {b}: {g.frames.get(b)} frames reached the screen, '
                  f'as many as the mem backend showed ({frames})')
        before, after = g.dumps.get(f'{b}-console'), g.dumps.get(f'{b}-console-after')
        rep.check(before is not None and before == after,
                  f'{name}: {b}: the console is back after the daemon exits')


def solid_scene(w, h):
    """vm/guest/master.sh's frame: a clear and one opaque rectangle."""
    img = fill_rect((w, h, bytes((0x33, 0x66, 0x99)) * (w * h)), (100, 50, 300, 170),
                    (0xff, 0xcc, 0x00))
    return img


def scenario_master(rep, args):
    """DRM master held by another process, then released."""
    g = run_guest(rep, args, 'master', VIRTIO, 'virtio_gpu', 'master')
    held, waiting, regained = (g.dumps.get(k) for k in ('held', 'waiting', 'regained'))
    rep.check(held is not None and held == waiting,
              'master: nothing reaches the screen while another process is DRM master')
    err = max_error(regained, solid_scene(640, 480)) if regained else None
    rep.check(err == 0, 'master: the whole frame is drawn once master is free',
              f'max error {err}')


def scenario_valgrind(rep, args):
    """Memcheck on the backends and the daemon in the guest (opt-in: slow)."""
    run_guest(rep, args, 'valgrind', VIRTIO, 'virtio_gpu', 'valgrind', 'vm.args=drm+fbdev',
              timeout=1500)


# The GUD emulator (vm/gudemu.c) writes its framebuffer file to the guest's
# /dev/vda, this image on the host: a header, then the pixels.
GUD_IMAGE_BYTES = 8 << 20
GUD_HEADER = struct.Struct('<8I8Q')
GUD_FIELDS = ('magic header_size width height format stride enabled connects buffers '
              'lz4_buffers pixels wire_bytes rejected bad_data commits generation').split()
GUD_POISON = 0x5a
GUD_XRGB8888, GUD_RGB565, GUD_R8 = 0x80, 0x40, 0x08
GUD_PROBE_MODEL = '--lz4+--status-on-set+--max-buffer+262144+--formats+xrgb8888,rgb565,r8'


def gud_rgb(fmt, row):
    """One row of the emulator's pixels as 8-bit RGB, as memhost shows the mem backend's."""
    if fmt == GUD_XRGB8888:
        return memhost._rgb_xrgb8888(row)
    if fmt == GUD_RGB565:
        return memhost._rgb_rgb565(row)
    return bytes(v for v in row for _ in range(3))


def read_gud(path):
    """(header fields, (width, height, RGB bytes)) of the emulator's image."""
    with open(path, 'rb') as f:
        data = f.read(GUD_HEADER.size)
        hdr = dict(zip(GUD_FIELDS, GUD_HEADER.unpack(data)))
        if hdr['magic'] != 0x46445547:
            raise ValueError(path + ': no GUD emulator header')
        f.seek(hdr['header_size'])
        w, h, stride = hdr['width'], hdr['height'], hdr['stride']
        px = f.read(stride * h)
    rgb = b''.join(gud_rgb(hdr['format'], px[y * stride:(y + 1) * stride]) for y in range(h))
    return hdr, (w, h, rgb)


def gud_disk(args, name):
    """A fresh image for the guest's /dev/vda, and the QEMU options for it."""
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, name + '.gudfb')
    with open(path, 'wb') as f:
        f.truncate(GUD_IMAGE_BYTES)
    return path, ['-drive', f'file={path},format=raw,if=virtio']


def gud_handler(path, stats):
    """Answers 'gudfb NAME' (and the session's 'dump NAME') from the image,
    once the emulator has stopped writing it for 150 ms."""
    def handle(g, words):
        if words[0] not in ('gudfb', 'dump'):
            return None
        last, deadline = None, time.monotonic() + 3
        while True:
            got = read_gud(path)
            if (last and got[0]['generation'] == last[0]['generation']) or \
                    time.monotonic() > deadline:
                break
            last = got
            time.sleep(0.15)
        stats[words[1]], g.dumps[words[1]] = got
        return 'ok'
    return handle


def gud_probe_frame():
    """vm/gudprobe.c's frame: the probe pattern, then its LZ4 rectangle."""
    w, h, px = probe_pattern(640, 480)
    px = bytearray(px)
    for y in range(60, 160):
        for x in range(100, 300):
            i = 3 * (y * w + x)
            px[i:i + 3] = bytes((255 - ((7 * x) & 255), (2 * y) & 255, 0x40))
    return (w, h, bytes(px))


def scenario_gud_probe(rep, args):
    """The GUD emulator against a libusb host written by hand (vm/gudprobe.c)."""
    path, drive = gud_disk(args, 'gud-probe')
    stats = {}
    g = run_guest(rep, args, 'gud-probe', VIRTIO + drive, 'virtio_gpu', 'gudprobe',
                  f'vm.args={GUD_PROBE_MODEL}', gud_handler(path, stats))
    expected = gud_probe_frame()
    got, st = g.dumps.get('gud-probe'), stats.get('gud-probe', {})
    err = max_error(got, expected) if got else None
    rep.check(err == 0, 'gud-probe: the framebuffer shows the frame and the LZ4 rectangle',
              f'max error {err}')
    bands = -(-480 // (262144 // 2560))
    want = {'buffers': bands + 1, 'lz4_buffers': 1, 'pixels': 640 * 480 + 200 * 100,
            'rejected': 5, 'bad_data': 0, 'commits': 1, 'connects': 1, 'enabled': 1,
            'format': GUD_XRGB8888}
    rep.check(all(st.get(k) == v for k, v in want.items()),
              f'gud-probe: the emulator counted {bands} bands, 1 LZ4 buffer and 5 refusals',
              f'{st} wanted {want}')
    off = g.dumps.get('gud-unplugged')
    rep.check(off is not None and set(off[2]) == {GUD_POISON}
              and stats['gud-unplugged']['enabled'] == 0,
              'gud-probe: unplugged, the emulator forgets the picture')


def luma(img):
    """R8 as the gud backend documents it (BT.601 in 1/256), shown grey."""
    w, h, px = img
    out = bytearray(len(px))
    for i in range(0, len(px), 3):
        out[i:i + 3] = bytes(((77 * px[i] + 150 * px[i + 1] + 29 * px[i + 2] + 128) >> 8,)) * 3
    return (w, h, bytes(out))


# vm/guest/gud.sh's runs: name, the mem spec rendering the same, how that
# rendering is shown in the display's format, the format the display must
# be driven in, whether LZ4 must be used (None: either).
GUD_RUNS = [('lz4', 'mem:640x480:xrgb8888', None, GUD_XRGB8888, True),
            ('nolz4', 'mem:640x480:xrgb8888', None, GUD_XRGB8888, False),
            ('rgb565', 'mem:640x480:rgb565', None, GUD_RGB565, None),
            ('r8', 'mem:640x480:xrgb8888', luma, GUD_R8, None)]


def check_gud_run(rep, g, stats, run, expected):
    """One run of the session on the emulated display."""
    name, _, shown, fmt, lz4 = run
    if shown:
        expected = {label: shown(img) for label, img in expected.items()}
    got = {label: g.dumps.get(f'{name}-{label}') for label in expected}
    for label, img in expected.items():
        err = max_error(got[label], img) if got[label] else None
        rep.check(err == 0, f'gud: {name}: {label} shows the mem backend\'s frame',
                  f'max error {err}')
    for label, (earlier, what) in SAME.items():
        rep.check(got[label] is not None and got[label] == got[earlier], f'gud: {name}: {what}')
    last = stats.get(f'{name}-after-kill', {})
    rep.check(last.get('format') == fmt, f'gud: {name}: driven in format {fmt:#x}',
              str(last.get('format')))
    rep.check(last.get('buffers', 0) > 0 and last.get('rejected') == 0 and
              last.get('bad_data') == 0,
              f'gud: {name}: {last.get("buffers")} buffers taken, none refused or corrupt',
              str(last))
    if lz4 is not None:
        rep.check((last.get('lz4_buffers', 0) > 0) == lz4,
                  f'gud: {name}: LZ4 {"used" if lz4 else "never used"} '
                  f'({last.get("lz4_buffers")} of {last.get("buffers")} buffers)')


def check_gud_replug(rep, g, stats):
    """Unplugged under a connected client, then back: the last frame whole."""
    before = solid_scene(640, 480)
    after = fill_rect(before, (300, 200, 500, 400), (0x20, 0xc0, 0x40))
    for label, img in (('plugged', before), ('replugged', after)):
        got = g.dumps.get(f'lz4-{label}')
        err = max_error(got, img) if got else None
        rep.check(err == 0, f'gud: {label}: the client\'s frame on the display',
                  f'max error {err}')
    off = g.dumps.get('lz4-unplugged')
    rep.check(off is not None and set(off[2]) == {GUD_POISON},
              'gud: unplugged: the display lost its picture (so the replug redraws it whole)')
    st = stats.get('lz4-replugged', {})
    rep.check(st.get('connects') == 2 and st.get('commits') == 2,
              'gud: replugged: the daemon probed and set the mode again', str(st))


def scenario_gud(rep, args):
    """rasterd's gud backend on the emulated USB display."""
    path, drive = gud_disk(args, 'gud')
    stats = {}
    g = run_guest(rep, args, 'gud', VIRTIO + drive, 'virtio_gpu', 'gud',
                  handler=gud_handler(path, stats), timeout=240)
    session = os.path.join(args.build, 'vm', 'session')
    expected = {}
    for run in GUD_RUNS:
        if run[1] not in expected:
            expected[run[1]] = memhost.run(args.build, session, run[1])[0]
        check_gud_run(rep, g, stats, run, expected[run[1]])
    check_gud_replug(rep, g, stats)


class Args:
    def __init__(self, argv):
        self.build, self.kernel, self.initrd = argv[1:4]
        self.out = os.path.join(self.build, 'vm', 'out')
        self.only = argv[4] if len(argv) > 4 else None


def main():
    args = Args(sys.argv)
    rep = Report()
    scenarios = {
        'probe': scenario_probe,
        'present-virtio': lambda r, a: scenario_present(r, a, 'virtio', VIRTIO, 'virtio_gpu',
                                                        ['drm', 'fbdev'], 0),
        # RGB565, dithered: within one 5-bit step (255 / 31) of the 8-bit frame.
        # drm:,xrgb8888 overrides cirrus's preferred 16-bit depth.
        'present-cirrus': lambda r, a: scenario_present(r, a, 'cirrus', CIRRUS, 'cirrus',
                                                        ['drm', 'fbdev', 'drm:,xrgb8888'], 9,
                                                        blanks=False),
        # cirrus's fbdev emulation in 24 bpp: RGB888, three bytes a pixel.
        'present-cirrus-rgb888': lambda r, a: scenario_present(
            r, a, 'cirrus-rgb888', CIRRUS, 'cirrus', ['fbdev'], 0, 'video=VGA-1:640x480-24',
            blanks=False),
        'master': scenario_master,
        'gud-probe': scenario_gud_probe,
        'gud-daemon': scenario_gud,
        'daemon-virtio': lambda r, a: scenario_daemon(r, a, 'daemon-virtio', VIRTIO,
                                                      'virtio_gpu', ['drm', 'fbdev'],
                                                      'mem:640x480:xrgb8888',
                                                      'two pages, panning'),
        'daemon-cirrus': lambda r, a: scenario_daemon(r, a, 'daemon-cirrus', CIRRUS, 'cirrus',
                                                      ['drm::640x480', 'fbdev'],
                                                      'mem:640x480:rgb565,dither',
                                                      'one page, damage copy',
                                                      'video=VGA-1:640x480'),
        'gpio': lambda r, a: gpiocheck.scenario(r, a, run_guest, VIRTIO),
    }
    # Only when asked for by name.
    opt_in = {'valgrind': scenario_valgrind}
    if args.only in opt_in:
        scenarios = {args.only: opt_in[args.only]}
    for name, scenario in scenarios.items():
        if args.only and args.only not in name:
            continue
        for attempt in range(1, TIME_TRIES + 1):
            try:
                scenario(rep, args)
            except Exception as e:  # a broken scenario is a failure, never a skip
                rep.check(False, name, repr(e))
            if attempt == TIME_TRIES or not rep.only_time_missed():
                break
            rep.drop(name, attempt)
        rep.tell()
    print(f'{rep.passed} passed, {rep.failed} failed')
    return 1 if rep.failed else 0


if __name__ == '__main__':
    sys.exit(main())
