#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The VM suite: boot guests on real kernel display drivers, let the guest
scripts run rasterd on them, and compare the host's screendumps with the
mem backend's rendering of the same scenes. Prints ok/not ok per check and
'N passed, N failed'.
usage: vm/check.py BUILD_DIR KERNEL INITRD"""

import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qemu  # noqa: E402

VIRTIO = ['-vga', 'none', '-device', 'virtio-gpu-pci']
CIRRUS = ['-vga', 'cirrus']


class Report:
    def __init__(self):
        self.passed = self.failed = 0

    def check(self, ok, name, why=''):
        if ok:
            self.passed += 1
            print(f'ok - {name}')
        else:
            self.failed += 1
            print(f'not ok - {name}' + (f': {why}' if why else ''))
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


def run_guest(rep, args, name, display, mod, test, handler=None):
    g = qemu.Guest(args.kernel, args.initrd, args.out, name, display, mod, test)
    t0 = time.monotonic()
    g.boot()
    done = g.serve(handler=handler)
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


class Args:
    def __init__(self, argv):
        self.build, self.kernel, self.initrd = argv[1:4]
        self.out = os.path.join(self.build, 'vm', 'out')


def main():
    args = Args(sys.argv)
    rep = Report()
    for scenario in (scenario_probe,):
        try:
            scenario(rep, args)
        except Exception as e:  # a broken scenario is a failure, never a skip
            rep.check(False, scenario.__name__, repr(e))
    print(f'{rep.passed} passed, {rep.failed} failed')
    return 1 if rep.failed else 0


if __name__ == '__main__':
    sys.exit(main())
