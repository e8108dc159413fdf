# SPDX-License-Identifier: MIT
"""Panel events: blanking the mem display comes back as a POWER event;
brightness without a backlight is refused; no button, no INPUT event."""
import selectors
import time

import pytest

import rasterd


def next_power(conn, timeout=5.0):
    """Wait on the socket (as an event loop would) until a POWER event is queued."""
    sel = selectors.DefaultSelector()
    sel.register(conn, selectors.EVENT_READ)
    deadline = time.monotonic() + timeout
    try:
        while True:
            ev = conn.next_power()
            if ev is not None or time.monotonic() > deadline:
                return ev
            sel.select(max(0.0, deadline - time.monotonic()))
            conn.dispatch()
    finally:
        sel.close()


def test_blank_and_unblank_are_power_events(conn):
    assert rasterd.Caps.PANEL in conn.info.caps
    conn.subscribe(["power"])
    conn.blank(True)
    conn.sync()
    ev = next_power(conn)
    assert ev is not None and ev.blanked and ev.reason == rasterd.PowerReason.REQUEST
    assert ev.brightness is None               # the mem display has no backlight
    conn.blank(False)
    conn.sync()
    again = next_power(conn)
    assert again is not None and not again.blanked and again.seq > ev.seq
    assert conn.next_input() is None
    assert conn.events_dropped() == 0


def test_brightness_without_a_backlight_is_refused(conn):
    conn.set_brightness(50)
    with pytest.raises(rasterd.StateRefused) as e:
        conn.sync()
    assert e.value.call == "set_brightness"


def test_unsubscribed_events_are_not_queued(conn):
    conn.subscribe(0)
    conn.blank(True)
    conn.blank(False)
    conn.sync()
    conn.dispatch()
    assert conn.next_power() is None
