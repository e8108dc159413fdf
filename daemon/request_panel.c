/* SPDX-License-Identifier: MIT */
/*
 * The panel's requests (SUBSCRIBE, BLANK, SET_BRIGHTNESS) and the
 * delivery of INPUT and POWER events to the connections that subscribed.
 * A connection's waiting events are a ring of SESSION_PANEL_EVENTS: the
 * oldest is dropped (and counted) when another comes while it is full,
 * and they move into its event queue only while that holds less than
 * PANEL_EVENTS_ROOM bytes. A subscriber that reads nothing thus costs
 * the daemon a fixed amount and keeps its connection; it sees the latest
 * events when it reads again.
 */
#include <errno.h>
#include <string.h>

#include "clock.h"
#include "log.h"
#include "request.h"

static void do_subscribe(struct client *c, uint32_t events)
{
	c->panel.subscribed = events;
}

static void do_blank(const struct request_env *env, struct client *c, bool blank)
{
	if (!env->panel || panel_blank(env->panel, blank, clock_now_ns()) == -ENOTSUP)
		request_refuse(c, PROTO_BLANK, PROTO_ERR_STATE,
			       "nothing can blank this display (no blank hook, backlight line or "
			       "sysfs backlight)");
}

static void do_set_brightness(const struct request_env *env, struct client *c, unsigned percent)
{
	int ret = env->panel ? panel_set_brightness(env->panel, percent) : -ENOTSUP;

	if (ret == -ENOTSUP)
		request_refuse(c, PROTO_SET_BRIGHTNESS, PROTO_ERR_STATE,
			       "the display has no dimmable backlight (--backlight)");
	else if (ret < 0)
		request_refuse(c, PROTO_SET_BRIGHTNESS, PROTO_ERR_STATE,
			       "writing the backlight failed");
}

bool request_panel(const struct request_env *env, struct client *c, const struct proto_request *req)
{
	switch (req->opcode) {
	case PROTO_SUBSCRIBE:
		do_subscribe(c, req->u.subscribe.events);
		return true;
	case PROTO_BLANK:
		do_blank(env, c, req->u.blank.blank != 0);
		return true;
	case PROTO_SET_BRIGHTNESS:
		do_set_brightness(env, c, req->u.set_brightness.percent);
		return true;
	default:
		return false;
	}
}

static void queue(struct client *c, const struct panel_event *ev)
{
	struct panel_events *q = &c->panel;

	if (q->count == SESSION_PANEL_EVENTS) {
		if (!q->dropped)
			log_debug("client %d does not read its panel events; dropping the oldest",
				  (int)c->conn->pid);
		q->dropped++;
		q->head = (q->head + 1) % SESSION_PANEL_EVENTS;
		q->count--;
	}
	q->queue[(q->head + q->count) % SESSION_PANEL_EVENTS] = *ev;
	q->count++;
}

void request_panel_input(struct client *c, const struct proto_input *in)
{
	struct panel_event ev = {.opcode = PROTO_INPUT, .u.input = *in};

	if (c->hello_done && (c->panel.subscribed & PROTO_SUBSCRIBE_INPUT))
		queue(c, &ev);
}

void request_panel_power(struct client *c, const struct proto_power *p)
{
	struct panel_event ev = {.opcode = PROTO_POWER, .u.power = *p};

	if (c->hello_done && (c->panel.subscribed & PROTO_SUBSCRIBE_POWER))
		queue(c, &ev);
}

void request_panel_flush(struct client *c)
{
	struct panel_events *q = &c->panel;

	while (q->count && c->conn->out_len < PANEL_EVENTS_ROOM && !c->conn->dead) {
		const struct panel_event *ev = &q->queue[q->head];

		if (ev->opcode == PROTO_INPUT)
			conn_send(c->conn, PROTO_INPUT, 0, &ev->u.input, sizeof(ev->u.input), NULL,
				  0);
		else
			conn_send(c->conn, PROTO_POWER, 0, &ev->u.power, sizeof(ev->u.power), NULL,
				  0);
		q->head = (q->head + 1) % SESSION_PANEL_EVENTS;
		q->count--;
	}
}
