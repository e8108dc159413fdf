// SPDX-License-Identifier: MIT
/*
 * Events from the daemon: reading and framing them, acting on each (INPUT
 * and POWER go to panel.c's queues), and the calls that wait for one
 * (rd_sync, rd_wait_presented) or poll for them (rd_dispatch).
 */
#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

#include "client.h"

#define IN_MIN_BYTES 4096u

int events_refusal_errno(uint32_t code)
{
	switch (code) {
	case PROTO_ERR_BAD_OPCODE:
		return -EOPNOTSUPP;
	case PROTO_ERR_BAD_SIZE:
		return -EMSGSIZE;
	case PROTO_ERR_BAD_VALUE:
		return -EINVAL;
	case PROTO_ERR_LIMIT:
		return -E2BIG;
	case PROTO_ERR_VERSION:
		return -EPROTONOSUPPORT;
	case PROTO_ERR_STATE:
		return -EBADFD;
	case PROTO_ERR_NO_MEMORY:
		return -ENOMEM;
	default:
		return -EIO;
	}
}

static int take_welcome(struct rd_conn *c, const struct proto_welcome *w)
{
	if (c->welcomed)
		return -EPROTO;
	c->welcomed = true;
	c->info = (struct rd_info){
		.version = w->version,
		.width = w->width,
		.height = w->height,
		.format = w->format,
		.caps = w->caps,
		.max_message = w->max_message,
		.max_points = w->max_points,
		.max_contours = w->max_contours,
		.max_clients = w->max_clients,
		.max_client_memory = w->max_client_memory,
	};
	return 0;
}

/* A refusal as struct rd_error has it. */
static void describe(struct rd_error *err, const struct proto_event *ev)
{
	const struct proto_error_event *e = &ev->u.error.e;

	err->request = e->request;
	err->code = e->code;
	memcpy(err->message, ev->u.error.text, e->len);
	err->message[e->len] = '\0';
}

static int take_error(struct rd_conn *c, const struct proto_event *ev)
{
	const struct proto_error_event *e = &ev->u.error.e;

	/* Request 0: the connection itself is refused, or ended. */
	if (e->request == 0 && e->code == PROTO_ERR_LIMIT)
		return -EUSERS;
	if (e->request == 0 && e->code == PROTO_ERR_STATE)
		return -EACCES;
	if (e->request == 0)
		return events_refusal_errno(e->code);
	if (e->request > c->requests)
		return -EPROTO;
	if (c->reply && c->reply->request == e->request) {
		c->reply->result = events_refusal_errno(e->code);
		if (c->reply->error)
			describe(c->reply->error, ev);
		return 0;
	}
	if (c->refused)
		return 0;
	c->refused = true;
	describe(&c->error, ev);
	return 0;
}

static int take_presented(struct rd_conn *c, const struct proto_presented *p)
{
	if (p->frame == 0 || p->frame > c->presents)
		return -EPROTO;
	if (p->frame > c->presented) {
		c->presented = p->frame;
		c->presented_ns = p->time_ns;
	}
	return 0;
}

static int take_sync_done(struct rd_conn *c, const struct proto_sync_done *s)
{
	if (!c->sync_token || s->token != c->sync_token)
		return -EPROTO;
	c->sync_done = true;
	return 0;
}

/* Any other event answers the awaited reply, or is unasked for. */
static int take_reply(struct rd_conn *c, const struct proto_event *ev)
{
	struct conn_reply *r = c->reply;

	if (!r || r->opcode != ev->opcode || r->result != 1)
		return -EPROTO;
	return r->take(r, ev);
}

static int take_event(struct rd_conn *c, const void *msg, size_t len)
{
	struct proto_event ev;

	if (proto_decode_event(msg, len, &ev) < 0)
		return -EPROTO;
	if (!c->welcomed && ev.opcode != PROTO_WELCOME && ev.opcode != PROTO_ERROR)
		return -EPROTO;
	switch (ev.opcode) {
	case PROTO_WELCOME:
		return take_welcome(c, &ev.u.welcome);
	case PROTO_ERROR:
		return take_error(c, &ev);
	case PROTO_PRESENTED:
		return take_presented(c, &ev.u.presented);
	case PROTO_SYNC_DONE:
		return take_sync_done(c, &ev.u.sync_done);
	case PROTO_INPUT:
		return panel_take_input(c, &ev.u.input);
	case PROTO_POWER:
		return panel_take_power(c, &ev.u.power);
	default:
		return take_reply(c, &ev);
	}
}

/* Act on every whole event in the input buffer; keep a partial one. */
static int take_whole(struct rd_conn *c)
{
	struct proto_header h;
	size_t off = 0;
	int count = 0, ret;

	while (c->in_len - off >= sizeof(h)) {
		memcpy(&h, c->in + off, sizeof(h));
		if (proto_check_header(&h) < 0)
			return conn_fail(c, -EPROTO);
		if (h.size > c->in_len - off)
			break;
		ret = take_event(c, c->in + off, h.size);
		if (ret < 0)
			return conn_fail(c, ret);
		off += h.size;
		count++;
	}
	memmove(c->in, c->in + off, c->in_len - off);
	c->in_len -= off;
	return count;
}

/* Room for the rest of a partial event (its header was checked), or more. */
static int make_room(struct rd_conn *c)
{
	struct proto_header h;
	size_t need = IN_MIN_BYTES;
	uint8_t *p;

	if (c->in_len >= sizeof(h)) {
		memcpy(&h, c->in, sizeof(h));
		if (h.size > need)
			need = h.size;
	}
	if (need <= c->in_cap)
		return 0;
	p = realloc(c->in, need);
	if (!p)
		return conn_fail(c, -ENOMEM);
	c->in = p;
	c->in_cap = need;
	return 0;
}

int events_read(struct rd_conn *c)
{
	int handled = 0, ret;
	ssize_t n;

	while (!c->fatal) {
		ret = make_room(c);
		if (ret < 0)
			return ret;
		n = recv(c->fd, c->in + c->in_len, c->in_cap - c->in_len, MSG_DONTWAIT);
		if (n == 0)
			return conn_fail(c, -ECONNRESET);
		if (n < 0 && errno == EINTR)
			continue;
		if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK))
			return handled;
		if (n < 0)
			return conn_fail(c, -errno);
		c->in_len += (size_t)n;
		ret = take_whole(c);
		if (ret < 0)
			return ret;
		handled += ret;
	}
	return c->fatal;
}

static int64_t now_ms(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (int64_t)t.tv_sec * 1000 + t.tv_nsec / 1000000;
}

/* What is left of timeout_ms since start: -1 for none, 0 when it is over. */
static int remaining_ms(int timeout_ms, int64_t start)
{
	int64_t left;

	if (timeout_ms < 0)
		return -1;
	left = start + timeout_ms - now_ms();
	return left > 0 ? (int)left : 0;
}

int events_wait(struct rd_conn *c, bool (*done)(const struct rd_conn *c),
		int timeout_ms)
{
	int64_t start = now_ms();
	struct pollfd p = { .fd = c->fd, .events = POLLIN };
	int ret, wait;

	/* what the flush reads may already be the answer, even from a closing peer */
	conn_flush(c);
	while (!done(c)) {
		if (c->fatal)
			return c->fatal;
		wait = remaining_ms(timeout_ms, start);
		if (wait == 0)
			return -ETIMEDOUT;
		ret = poll(&p, 1, wait);
		if (ret < 0 && errno != EINTR)
			return conn_fail(c, -errno);
		if (ret > 0)
			events_read(c);
	}
	return 0;
}

static bool reply_over(const struct rd_conn *c)
{
	return c->reply->result != 1;
}

int events_await(struct rd_conn *c, struct conn_reply *r)
{
	int ret;

	r->request = c->requests;
	r->result = 1;
	c->reply = r;
	ret = events_wait(c, reply_over, -1);
	c->reply = NULL;
	return ret < 0 ? ret : r->result;
}

int rd_dispatch(struct rd_conn *c)
{
	if (c->fatal)
		return c->fatal;
	return events_read(c);
}

static bool synced(const struct rd_conn *c)
{
	return c->sync_done;
}

/* Describe the fatal error in err (request 0) and return it. */
static int report_fatal(struct rd_conn *c, struct rd_error *err)
{
	if (err) {
		err->request = 0;
		err->code = 0;
		strncpy(err->message, strerror(-c->fatal), RD_MAX_ERROR_TEXT);
		err->message[RD_MAX_ERROR_TEXT] = '\0';
	}
	return c->fatal;
}

int rd_sync(struct rd_conn *c, struct rd_error *err)
{
	struct proto_sync s = { c->requests + 1 };
	int ret;

	if (err)
		*err = (struct rd_error){ 0 };
	ret = conn_queue(c, PROTO_SYNC, 0, &s, sizeof(s), NULL, 0);
	if (ret == 0) {
		c->sync_token = s.token;
		c->sync_done = false;
		ret = events_wait(c, synced, -1);
		c->sync_token = 0;
	}
	if (ret < 0 || !c->sync_done)
		return c->fatal ? report_fatal(c, err) : ret;
	if (!c->refused)
		return 0;
	c->refused = false;
	if (err)
		*err = c->error;
	return events_refusal_errno(c->error.code);
}

static bool frame_shown(const struct rd_conn *c)
{
	return c->presented >= c->wait_frame;
}

int rd_wait_presented(struct rd_conn *c, uint32_t frame, int timeout_ms)
{
	if (c->fatal)
		return c->fatal;
	if (frame == 0 || frame > c->presents)
		return -EINVAL;
	c->wait_frame = frame;
	return events_wait(c, frame_shown, timeout_ms);
}

uint32_t rd_presented(const struct rd_conn *c, uint64_t *time_ns)
{
	if (time_ns)
		*time_ns = c->presented_ns;
	return c->presented;
}
