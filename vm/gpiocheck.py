# SPDX-License-Identifier: MIT
"""check.py's gpio scenario: one guest (vm/guest/gpio.sh) with gpio-sim
built out of tree. The guest sends what it recorded as traces; the checks
are here. Three independent records meet: the kernel's gpio_value trace
(every output value set, exact CLOCK_MONOTONIC time), the watcher's samples
of the sim_gpioN/value files and the mem backend's header (each change
known to lie between two samples about 1 ms apart), and the times the
guest's programs took around what they did (marks, writes, sets)."""

LINES = ['lcd-reset', 'lcd-backlight', 'btn-ok', 'btn-back', 'held', 'probe-out',
         'probe-in', 'spare']
RESET, BACKLIGHT, PROBE_OUT = 0, 1, 5
DEBOUNCE_MS = 60
# How late a button's reported time may come after the edge that settled
# it, beyond the debounce: the daemon's wake-up under TCG.
EVENT_SLACK_NS = 50_000_000


class Traces:
    """What the guest sent: NAME -> list of lines (lists of words)."""

    def __init__(self):
        self.data = {}

    def handler(self, guest, words):
        if words[0] != 'trace' or len(words) < 2:
            return None
        self.data.setdefault(words[1], []).append(words[2:])
        return 'ok'

    def get(self, name):
        return self.data.get(name, [])


def trace_events(lines, event):
    """(time ns, the words after 'EVENT:') of each EVENT in trace lines."""
    out = []
    for w in lines:
        if event + ':' not in w:
            continue
        i = w.index(event + ':')
        sec, _, usec = w[i - 1].rstrip(':').partition('.')
        out.append((int(sec) * 1_000_000_000 + int(usec.ljust(9, '0')[:9]), w[i + 1:]))
    return out


def kernel_sets(lines, gpio):
    """(time ns, value) of every 'set' of global GPIO gpio in trace lines."""
    return [(t, int(w[2])) for t, w in trace_events(lines, 'gpio_value')
            if len(w) >= 3 and int(w[0]) == gpio and w[1] == 'set']


def kernel_flips(lines):
    """The page flips the kernel completed, as (time, time, count so far)
    like the watcher's frames (exact times: both bounds the same)."""
    flips = trace_events(lines, 'drm_vblank_event_delivered')
    return [(t, t, i + 1) for i, (t, _) in enumerate(flips)]


def watched(lines, name):
    """(time, previous sample's time, value) of each change of name."""
    return [(int(w[0]), int(w[1]), w[3]) for w in lines if len(w) >= 4 and w[2] == name]


def marks(lines):
    """TEXT -> (t, prev): the script wrote the mark between the two samples."""
    return {' '.join(w[3:]): (int(w[0]), int(w[1])) for w in lines
            if len(w) >= 4 and w[2] == 'mark'}


def sample_gap_ms(lines):
    for w in lines:
        if len(w) >= 6 and w[2] == 'samples':
            return int(w[5]) / 1e6
    return None


def disagreement(sets, changes):
    """None when each change the watcher saw has a kernel set of its value
    after the previous change began and before the sample that saw it
    (the kernel traces a set just before it stores it), and there is at
    least one change (so that agreeing is not vacuous); else what does not
    agree."""
    if len(changes) < 2:
        return f'no change seen: {changes}'
    for (_, since, _), (t, prev, v) in zip(changes, changes[1:]):
        if not any(since - 1000 <= ts <= t + 1000 and str(val) == v for ts, val in sets):
            return f'change {(t, prev, v)} has no set in {sets}'
    return None


def check_harness(rep, tr):
    chip = tr.get('chip')
    base = int(chip[0][2]) if chip and len(chip[0]) == 3 else None
    info = tr.get('info')
    names = [w[1] for w in info[1:]]
    rep.check(info and info[0][-1] == '8' and names == LINES,
              'gpio: libgpiod sees the chip with its 8 named lines', repr(info))
    out = [(int(a), int(b), int(v)) for a, b, v in tr.get('harness-out')]
    seen = watched(tr.get('harness-watch'), 'out')
    levels = [int(v) for _, _, v in seen]
    rep.check(levels == [0, 1, 0, 1, 0], 'gpio: the watcher sees the libgpiod output\'s '
              'values 1 0 1 0 in sim_gpio5/value', repr(levels))
    on_time = len(seen) == 5 and all(t0 <= t and p <= t1 for (t0, t1, _), (t, p, _)
                                     in zip(out, seen[1:]))
    rep.check_time(on_time,
                   'gpio: each value seen by the watcher in the sample that followed its set',
                   f'sets {out}, seen {seen}')
    sets = kernel_sets(tr.get('harness-trace'), base + PROBE_OUT) if base is not None else []
    rep.check([v for _, v in sets] == [1, 0, 1, 0] and
              all(t0 - 1000 <= ts <= t1 + 1000 for (t0, t1, _), (ts, _) in zip(out, sets)),
              'gpio: the kernel\'s gpio_value trace has each set, inside the time of its call',
              f'sets {out}, trace {sets}')
    why = disagreement(sets, seen)
    rep.check(why is None, 'gpio: the watcher and the kernel trace agree', why)
    read = tr.get('edges-read')[1:]
    drive = tr.get('edges-drive')
    kinds = [w[1] for w in read]
    rep.check(kinds == ['rising', 'falling', 'rising', 'falling'],
              'gpio: pull-up/pull-down written to sim_gpio6/pull come back as edge events',
              repr(kinds))
    rep.check(len(read) == len(drive) and
              all(int(d[0]) <= int(r[0]) <= int(d[1]) for d, r in zip(drive, read)),
              'gpio: each edge\'s kernel timestamp lies inside the write that drove it',
              f'driven {drive}, read {read}')
    read = tr.get('burst-read')[1:]
    drive = tr.get('burst-drive')
    rep.check([w[1] for w in read] == ['rising', 'falling'] * 3 and len(drive) == 6 and
              all(int(d[0]) <= int(r[0]) <= int(d[1]) for d, r in zip(drive, read)),
              'gpio: each edge of a 2 ms burst reaches a reader, in order, on time',
              f'driven {drive}, read {read}')
    gap = sample_gap_ms(tr.get('harness-watch'))
    print(f'# gpio: watcher longest gap between samples {gap} ms')
    return base


def first_after(seq, t, pred=lambda e: True):
    return next((e for e in seq if e[0] >= t and pred(e)), None)


def check_panel(rep, tr, tag, base, active_low, drm=False):
    """Reset pulsed and released before the mem file exists; backlight on
    only once a frame is shown, off at BLANK, on after UNBLANK once the
    next frame is shown, off at SIGTERM; levels inverted when active-low.
    On drm, a frame is shown when the kernel delivers its page flip event
    (and the mem file's checks do not apply)."""
    on = 0 if active_low else 1
    watch = tr.get(f'{tag}-watch')
    trace = tr.get(f'{tag}-trace')
    mk = marks(watch)
    reset = kernel_sets(trace, base + RESET)
    light = kernel_sets(trace, base + BACKLIGHT)
    if not mk.get('start') or not mk.get('exited'):
        rep.check(False, f'gpio: {tag}: the guest ran the whole sequence', repr(mk))
        return
    steps = sorted(mk.items(), key=lambda kv: kv[1][0])
    print(f'# gpio: {tag}: ' + ', '.join(f'{k} {(t - mk["start"][0]) / 1e9:.2f} s'
                                          for k, (t, _) in steps))
    # The line may be requested at its released level first; then one
    # assertion, one release, and no other.
    first = next((i for i, (_, v) in enumerate(reset) if v == on), None)
    pulse = reset[first:first + 2] if first is not None else []
    rep.check(len(pulse) == 2 and pulse[1][1] == 1 - on and
              all(v != on for _, v in reset[:first] + reset[first + 1:]),
              f'gpio: {tag}: reset driven to {on} (asserted) once, then to {1 - on} (released)',
              repr(reset))
    mem = watched(watch, 'mem')
    frames = [(t, p, int(v)) for t, p, v in watched(watch, 'frame')]
    if drm:
        frames = kernel_flips(trace)
    elif len(pulse) == 2 and mem:
        width = (pulse[1][0] - pulse[0][0]) / 1e6
        gap = (mem[0][0] - pulse[1][0]) / 1e6
        rep.check(mem[0][1] > pulse[1][0],
                  f'gpio: {tag}: reset released before the backend opened its display '
                  f'(pulse {width:.1f} ms, display {gap:.1f} ms after release)',
                  f'mem file seen at {mem[0]}, release at {pulse[1][0]}')
    else:
        rep.check(False, f'gpio: {tag}: reset released before the backend opened its display',
                  f'reset {reset}, mem {mem}')
    ons = [(t, v) for t, v in light if v == on]
    offs = [(t, v) for t, v in light if v != on]
    shown = first_after(frames, 0, lambda e: e[2] >= 1)
    after = (ons[0][0] - shown[1]) / 1e6 if ons and shown else float('nan')
    rep.check(bool(ons) and shown is not None and shown[1] < ons[0][0],
              f'gpio: {tag}: backlight on ({on}) only once the first frame is shown '
              f'(on {after:.1f} ms after the last sample before it)',
              f'first frame seen {shown}, backlight sets {light}')
    # A mark was written between its two samples: what follows it came
    # after the earlier one, what precedes it before the later one.
    blank, unblank = mk.get('blank', (0, 0)), mk.get('unblank', (0, 0))
    off1 = first_after(offs, blank[1])
    rep.check(off1 is not None and off1[0] <= unblank[0] and
              not any(blank[0] < t < unblank[1] for t, _ in ons),
              f'gpio: {tag}: backlight off ({1 - on}) at BLANK and until UNBLANK', repr(light))
    if not drm:
        rep.check(any(blank[1] <= t <= unblank[0] and v == '1'
                      for t, _, v in watched(watch, 'blanked')),
                  f'gpio: {tag}: the mem backend shows blanked between BLANK and UNBLANK')
    before = [f for f in frames if f[0] <= unblank[1]]
    count = before[-1][2] if before else 0
    on2 = first_after(ons, unblank[1])
    nxt = first_after(frames, unblank[1], lambda e: e[2] > count)
    rep.check(on2 is not None and nxt is not None and nxt[1] < on2[0],
              f'gpio: {tag}: backlight on again after UNBLANK, once the next frame is shown',
              f'next frame seen {nxt}, backlight sets {light}')
    term, exited = mk['term'], mk['exited']
    rep.check(bool(light) and light[-1][1] != on and term[1] <= light[-1][0] <= exited[0],
              f'gpio: {tag}: backlight off ({1 - on}) at SIGTERM, before the daemon exits',
              f'sets {light}, SIGTERM {term}, exit {exited}')
    why = (disagreement(reset, watched(watch, 'reset')) or
           disagreement(light, watched(watch, 'backlight')))
    rep.check(why is None, f'gpio: {tag}: the watcher\'s levels agree with the kernel trace', why)


def check_buttons(rep, tr):
    """Exactly the clean and the bouncy presses, none for the burst, each
    reported at a time consistent with the edge that settled it."""
    events = [w for w in tr.get('events') if w and w[0] == 'input']
    got = [(w[2], w[3]) for w in events if len(w) >= 5]
    want = ([('ok', 'pressed'), ('ok', 'released')] * 2 +
            [('back', 'pressed'), ('back', 'released')])
    burst = tr.get('drive-burst')
    span = (int(burst[-1][1]) - int(burst[0][0])) / 1e6 if burst else None
    # A burst the host stalled past the debounce is a press: then the
    # events are a time bound's, not the daemon's.
    short = span is not None and span < DEBOUNCE_MS
    check = rep.check if short or span is None else rep.check_time
    check(got == want, 'gpio: buttons: one pressed and one released INPUT event per press, '
          'none for a burst shorter than the debounce', repr(tr.get('events')))
    rep.check_time(short, f'gpio: buttons: the burst lasted {span} ms, '
                   f'less than the {DEBOUNCE_MS} ms debounce')
    if got != want:
        return
    # Each event: the writes from the first edge of its change to the one
    # that settled it.
    d = {k: [(int(a), int(b), v) for a, b, v in tr.get(f'drive-{k}')]
         for k in ('clean', 'bouncy', 'back')}
    windows = [(d['clean'][0], d['clean'][0]), (d['clean'][1], d['clean'][1]),
               (d['bouncy'][0], d['bouncy'][2]), (d['bouncy'][3], d['bouncy'][5]),
               (d['back'][0], d['back'][0]), (d['back'][1], d['back'][1])]
    late = DEBOUNCE_MS * 1_000_000 + EVENT_SLACK_NS
    for w, (first, settled) in zip(events, windows):
        t = int(w[4])
        rep.check_time(first[0] <= t <= settled[1] + late,
                       f'gpio: buttons: {w[2]} {w[3]} reported at a time between its first '
                       f'edge and the settling edge + debounce ({(t - first[0]) / 1e6:.2f} ms '
                       f'after the first edge was driven, '
                       f'{(settled[0] - first[0]) / 1e6:.1f} ms of bounce)',
                       f'time {t}, driven {first} .. {settled}')


def check_idle(rep, tr, base):
    """--idle-timeout 1: a second after the last frame shown the backlight
    goes off and POWER says idle; a press wakes it (POWER wake, the press
    reported) and the backlight comes back once a frame is shown."""
    watch = tr.get('idle-watch')
    light = kernel_sets(tr.get('idle-trace'), base + BACKLIGHT)
    frames = [(t, p, int(v)) for t, p, v in watched(watch, 'frame')]
    press = marks(watch).get('press')
    drive = tr.get('idle-drive')
    if not press or not drive or not light:
        rep.check(False, 'gpio: idle: the guest ran the whole sequence', repr((press, light)))
        return
    pressed = int(drive[0][0])
    off = [t for t, v in light if v == 0 and t < pressed]
    shown = [f for f in frames if off and f[0] < off[-1]]
    if off and shown:
        late = (off[-1] - shown[-1][0]) / 1e6
        rep.check_time(shown[-1][1] + 1_000_000_000 < off[-1] < shown[-1][0] + 1_200_000_000,
                       f'gpio: idle: backlight off a second after the last frame shown '
                       f'({late:.0f} ms)', f'last frame {shown[-1]}, backlight sets {light}')
    else:
        rep.check(False, 'gpio: idle: backlight off a second after the last frame shown',
                  f'frames {frames}, backlight sets {light}')
    on = next((t for t, v in light if v == 1 and t > pressed), None)
    nxt = next((f for f in frames if f[0] > pressed), None)
    rep.check(on is not None and nxt is not None and nxt[1] < on,
              'gpio: idle: after a press the backlight is on again once a frame is shown',
              f'frames {frames}, backlight sets {light}, press driven at {pressed}')
    events = [' '.join(w) for w in tr.get('idle-events')]
    tail = [e for e in events if 'reason=request' not in e]
    # The wake and the press it reports come in either order.
    kinds = [' '.join(e.split()[:4]) for e in tail]
    rep.check(len(kinds) == 4 and kinds[0] == 'power blanked=1 brightness=none reason=idle' and
              sorted(kinds[1:3]) == ['input 0 ok pressed',
                                     'power blanked=0 brightness=none reason=wake'] and
              kinds[3] == 'input 0 ok released',
              'gpio: idle: POWER idle, then POWER wake with the press, then the release',
              repr(events))


def scenario(rep, args, run_guest, display):
    tr = Traces()
    run_guest(rep, args, 'gpio', display, 'virtio_gpu', 'gpio', handler=tr.handler,
              timeout=150)
    base = check_harness(rep, tr)
    if base is None:
        rep.check(False, 'gpio: the chip\'s first GPIO number known')
        return
    check_panel(rep, tr, 'panel', base, False)
    check_panel(rep, tr, 'panel-low', base, True)
    check_panel(rep, tr, 'panel-drm', base, False, drm=True)
    check_buttons(rep, tr)
    check_idle(rep, tr, base)
