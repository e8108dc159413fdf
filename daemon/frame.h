/* SPDX-License-Identifier: MIT */
/*
 * A client's frames on their way to the screen. PRESENT publishes frame
 * n (counted from 1); the present step composes it (queued to in flight)
 * or, when the backend cannot take it now, puts it back; once on screen
 * the server takes it to send PRESENTED. At most one frame is queued and
 * one in flight: a client's next PRESENT waits while one is queued.
 * Only these functions write the fields.
 */
#ifndef FRAME_H
#define FRAME_H

#include <stdbool.h>
#include <stdint.h>

struct frames {
	uint32_t count;	   /* PRESENTs carried out */
	uint32_t queued;   /* published, not yet composed (0: none) */
	uint32_t inflight; /* composed, not yet on screen (0: none) */
};

/* PRESENT was carried out: the new frame waits to be composed. */
static inline void frame_publish(struct frames *f)
{
	f->queued = ++f->count;
}

static inline bool frame_is_queued(const struct frames *f)
{
	return f->queued != 0;
}

/* Whether a frame is queued or in flight: its PRESENTED is still to come. */
static inline bool frame_is_owed(const struct frames *f)
{
	return f->queued != 0 || f->inflight != 0;
}

/* The output frame was composed: the queued frame is in it. */
static inline void frame_compose(struct frames *f)
{
	if (f->queued) {
		f->inflight = f->queued;
		f->queued = 0;
	}
}

/* The backend did not take the composed frame: it waits again. */
static inline void frame_back(struct frames *f)
{
	if (f->inflight) {
		f->queued = f->inflight;
		f->inflight = 0;
	}
}

/* The output frame is on screen: the number of the client's frame in it (0: none), now done. */
static inline uint32_t frame_take_presented(struct frames *f)
{
	uint32_t n = f->inflight;

	f->inflight = 0;
	return n;
}

#endif
