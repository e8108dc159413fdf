// SPDX-License-Identifier: MIT
/*
 * The display's power and the panel's events: SUBSCRIBE, BLANK and
 * SET_BRIGHTNESS, one request each, and the INPUT and POWER events that
 * events.c hands here, kept in a bounded ring per kind (the oldest
 * dropped and counted when full) until rd_next_input and rd_next_power
 * take them.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "client.h"

_Static_assert(RD_EVENT_INPUT == PROTO_SUBSCRIBE_INPUT && RD_EVENT_POWER == PROTO_SUBSCRIBE_POWER &&
		       RD_EVENT_ALL == PROTO_SUBSCRIBE_ALL,
	       "event bits");
_Static_assert(RD_INPUT_NAME == PROTO_INPUT_NAME, "button names");
_Static_assert((int)RD_POWER_WAKE + 1 == (int)PROTO_POWER_REASON_COUNT, "power reasons");
_Static_assert(RD_CAPS_PANEL == PROTO_CAPS_PANEL, "caps");

/* Allocate the queue of each kind in events that has none yet: 0 or -ENOMEM. */
static int make_queues(struct panel_events *p, uint32_t events)
{
	if ((events & RD_EVENT_INPUT) && !p->inputs)
		p->inputs = malloc(RD_EVENT_QUEUE * sizeof(*p->inputs));
	if ((events & RD_EVENT_POWER) && !p->powers)
		p->powers = malloc(RD_EVENT_QUEUE * sizeof(*p->powers));
	if (((events & RD_EVENT_INPUT) && !p->inputs) || ((events & RD_EVENT_POWER) && !p->powers))
		return -ENOMEM;
	return 0;
}

int rd_subscribe(struct rd_conn *c, uint32_t events)
{
	struct proto_subscribe m = {events};
	int ret;

	if (events & ~RD_EVENT_ALL)
		return -EINVAL;
	if (c->fatal)
		return c->fatal;
	ret = make_queues(&c->panel, events);
	if (ret == 0)
		ret = conn_queue(c, PROTO_SUBSCRIBE, 0, &m, sizeof(m), NULL, 0);
	if (ret < 0)
		return ret;
	c->panel.subscribed = events;
	c->panel.asked |= events;
	return 0;
}

int rd_blank(struct rd_conn *c, bool blank)
{
	struct proto_blank m = {blank};

	return conn_queue(c, PROTO_BLANK, 0, &m, sizeof(m), NULL, 0);
}

int rd_set_brightness(struct rd_conn *c, uint32_t percent)
{
	struct proto_set_brightness m = {percent};

	if (percent > 100)
		return -EINVAL;
	return conn_queue(c, PROTO_SET_BRIGHTNESS, 0, &m, sizeof(m), NULL, 0);
}

/* The slot of one more event: when the ring is full, the oldest's (dropped). */
static uint32_t ring_push(struct panel_ring *r)
{
	uint32_t slot = (r->head + r->len) % RD_EVENT_QUEUE;

	if (r->len < RD_EVENT_QUEUE) {
		r->len++;
		return slot;
	}
	r->head = (r->head + 1) % RD_EVENT_QUEUE;
	r->dropped++;
	return slot;
}

/* The slot of the oldest event, taken off the ring (which holds one). */
static uint32_t ring_pop(struct panel_ring *r)
{
	uint32_t slot = r->head;

	r->head = (r->head + 1) % RD_EVENT_QUEUE;
	r->len--;
	return slot;
}

/*
 * An event of kind was read: 1 to queue it, 0 to discard it, -EPROTO when
 * it was never asked for.
 */
static int wanted(struct panel_events *p, uint32_t kind)
{
	if (!(p->asked & kind))
		return -EPROTO;
	p->received++;
	return (p->subscribed & kind) ? 1 : 0;
}

int panel_take_input(struct rd_conn *c, const struct proto_input *in)
{
	struct rd_input *e;
	int ret = wanted(&c->panel, RD_EVENT_INPUT);

	if (ret <= 0)
		return ret;
	e = &c->panel.inputs[ring_push(&c->panel.input_ring)];
	e->seq = c->panel.received;
	e->button = in->button;
	e->pressed = in->pressed;
	e->time_ns = in->time_ns;
	memcpy(e->name, in->name, RD_INPUT_NAME);
	return 0;
}

int panel_take_power(struct rd_conn *c, const struct proto_power *p)
{
	struct rd_power *e;
	int ret = wanted(&c->panel, RD_EVENT_POWER);

	if (ret <= 0)
		return ret;
	e = &c->panel.powers[ring_push(&c->panel.power_ring)];
	e->seq = c->panel.received;
	e->blanked = p->blanked;
	e->brightness = p->brightness == PROTO_BRIGHTNESS_NONE ? RD_BRIGHTNESS_NONE
							       : (int32_t)p->brightness;
	e->reason = (enum rd_power_reason)p->reason;
	return 0;
}

int rd_next_input(struct rd_conn *c, struct rd_input *out)
{
	if (!out)
		return -EINVAL;
	if (!c->panel.input_ring.len)
		return 0;
	*out = c->panel.inputs[ring_pop(&c->panel.input_ring)];
	return 1;
}

int rd_next_power(struct rd_conn *c, struct rd_power *out)
{
	if (!out)
		return -EINVAL;
	if (!c->panel.power_ring.len)
		return 0;
	*out = c->panel.powers[ring_pop(&c->panel.power_ring)];
	return 1;
}

uint64_t rd_events_dropped(const struct rd_conn *c, uint32_t events)
{
	uint64_t n = 0;

	if (events & RD_EVENT_INPUT)
		n += c->panel.input_ring.dropped;
	if (events & RD_EVENT_POWER)
		n += c->panel.power_ring.dropped;
	return n;
}

void panel_finish(struct rd_conn *c)
{
	free(c->panel.inputs);
	free(c->panel.powers);
}
