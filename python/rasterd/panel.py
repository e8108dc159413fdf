# SPDX-License-Identifier: MIT
"""Panel events and display power of a Connection: subscriptions, blanking,
brightness, the INPUT and POWER queues."""
import ctypes

from . import _args as a
from . import _structs as s
from .constants import Event, PowerReason, BRIGHTNESS_NONE
from .records import InputEvent, PowerEvent


class Panel:
    """The panel methods of Connection (which supplies _call)."""

    def subscribe(self, events=Event.ALL):
        """The panel events wanted (Event flags, names, or 0 for none), replacing the last set."""
        self._call("subscribe", self._lib.rd_subscribe, a.bits(Event, events, "events"))

    def blank(self, blank=True):
        self._call("blank", self._lib.rd_blank, a.flag(blank, "blank"))

    def set_brightness(self, percent):
        self._call("set_brightness", self._lib.rd_set_brightness,
                   a.integer(percent, "percent", 0, 100))

    def next_input(self):
        """The oldest queued button event, or None."""
        ev = s.Input()
        if self._lib.rd_next_input(self._handle(), ctypes.byref(ev)) != 1:
            return None
        return InputEvent(ev.seq, ev.button, ev.pressed, ev.time_ns,
                          ev.name.decode("utf-8", "replace"))

    def next_power(self):
        """The oldest queued power event, or None."""
        ev = s.Power()
        if self._lib.rd_next_power(self._handle(), ctypes.byref(ev)) != 1:
            return None
        return PowerEvent(ev.seq, ev.blanked,
                          None if ev.brightness == BRIGHTNESS_NONE else ev.brightness,
                          PowerReason(ev.reason))

    def events_dropped(self, events=Event.ALL):
        return self._lib.rd_events_dropped(self._handle(), a.bits(Event, events, "events"))

