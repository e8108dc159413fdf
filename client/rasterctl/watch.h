/* SPDX-License-Identifier: MIT */
/*
 * rasterctl events: subscribe to the panel's INPUT and POWER events and
 * print one line per event, in the order they came, until a count is
 * reached or SIGINT or SIGTERM comes.
 */
#ifndef WATCH_H
#define WATCH_H

#include <stdint.h>

#include "rasterd.h"

/*
 * Subscribe conn to every kind of event, wait for the daemon to have
 * taken the subscription, then print each event as a line on standard
 * output, flushed at once:
 *
 *	input BUTTON NAME pressed|released TIME_NS
 *	power blanked=0|1 brightness=PERCENT|none reason=request|idle|wake
 *
 * until count lines (0: no limit) are printed or SIGINT or SIGTERM comes
 * (blocked meanwhile and taken through a signalfd, made once the
 * subscription is in place, so that it is the sign that the events flow).
 * 0; 1 when the daemon refused the subscription or standard output failed
 * (reported on standard error); or the library's fatal error.
 */
int watch_events(struct rd_conn *conn, uint64_t count);

#endif
