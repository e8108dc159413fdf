#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The VM bench: boot the guest on virtio-gpu (XRGB8888) and cirrus
(RGB565), run bench/vm/bench.sh (and vm/guest/gudbench.sh on the emulated
USB display), and write a table of presents per second,
PRESENT to PRESENTED latency (full frame against 1% damage), bytes written
to scanout per frame, and latency over one frame's memcpy in that guest.
Numbers are from QEMU/TCG: compare ratios, not absolute times.
usage: bench/vm/run.py BUILD_DIR KERNEL INITRD OUT.txt"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'vm'))
import qemu  # noqa: E402

DISPLAYS = [
    ('virtio-gpu', ['-vga', 'none', '-device', 'virtio-gpu-pci,xres=640,yres=480'],
     'virtio_gpu', 'drm+fbdev', ''),
    ('cirrus', ['-vga', 'cirrus'], 'cirrus', 'drm::640x480+fbdev', 'video=VGA-1:640x480'),
]


def gud_display(outdir):
    """The emulated USB display (vm/guest/gudbench.sh): its framebuffer disk."""
    os.makedirs(outdir, exist_ok=True)
    disk = os.path.join(outdir, 'gud.img')
    with open(disk, 'wb') as f:
        f.truncate(8 << 20)
    return ('gud', DISPLAYS[0][1] + ['-drive', f'file={disk},format=raw,if=virtio'],
            'virtio_gpu', '', '')


def parse(words):
    """'name spec mode frames N key value ...' to a dict."""
    row = {'backend': words[0], 'spec': words[1], 'mode': words[2]}
    row.update(zip(words[3::2], words[4::2]))
    return row


def main():
    build, kernel, initrd, out = sys.argv[1:5]
    rows, failures = [], []

    def handler(guest, words):
        if words[0] == 'bench':
            rows.append(dict(parse(words[1:]), display=guest.name))
            return 'ok'
        return None

    outdir = os.path.join(build, 'bench', 'vm')
    for name, display, mod, specs, append in DISPLAYS + [gud_display(outdir)]:
        test = 'gudbench' if name == 'gud' else 'bench'
        g = qemu.Guest(kernel, initrd, outdir, name, display, mod, test,
                       f'vm.args={specs} {append}')
        g.boot()
        if not g.serve(timeout=300, handler=handler):
            failures.append(f'{name}: the guest did not finish (see {g.log})')
        g.shutdown()
        failures += [f'{name}: {what}' for ok, what in g.results if not ok]
    lines = ['# rasterd VM bench (QEMU/TCG, 640x480; latency = PRESENT to PRESENTED)',
             f'{"display":11} {"backend":7} {"damage":6} {"presents/s":>10} '
             f'{"mean ms":>8} {"max ms":>8} {"bytes/frame":>11} {"memcpy ms":>9} '
             f'{"lat/memcpy":>10}']
    for r in rows:
        ratio = float(r['latency_mean_ms']) / max(float(r['memcpy_frame_ms']), 1e-9)
        lines.append(f'{r["display"]:11} {r["backend"]:7} {r["mode"]:6} '
                     f'{float(r["presents_per_s"]):10.1f} {float(r["latency_mean_ms"]):8.3f} '
                     f'{float(r["latency_max_ms"]):8.3f} {r.get("bytes_per_frame", "?"):>11} '
                     f'{float(r["memcpy_frame_ms"]):9.3f} {ratio:10.1f}')
    lines += ['# failed: ' + f for f in failures]
    text = '\n'.join(lines) + '\n'
    os.makedirs(os.path.dirname(out) or '.', exist_ok=True)
    open(out, 'w').write(text)
    print(text, end='')
    return 1 if failures or not rows else 0


if __name__ == '__main__':
    sys.exit(main())
