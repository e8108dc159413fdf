// SPDX-License-Identifier: MIT
/* rd_server_info: the round trip of SERVER_INFO, answered by one SERVER_INFO_DATA. */
#include <errno.h>
#include <string.h>

#include "client.h"
#include "proto.h"

_Static_assert(RD_CAPS_SERVER_INFO == PROTO_CAPS_SERVER_INFO, "caps");
_Static_assert(RD_MAX_INFO_TEXT == PROTO_MAX_INFO_TEXT, "info texts");

/* The answer awaited by rd_server_info. */
struct info_reply {
	struct conn_reply reply; /* first: take_info() gets the target from it */
	struct rd_server_info *out;
};

/* len bytes of text (no NUL among them) as a C string at dst: 0, or -EPROTO. */
static int copy_text(char *dst, const char *text, uint32_t len)
{
	if (memchr(text, '\0', len))
		return -EPROTO;
	memcpy(dst, text, len);
	dst[len] = '\0';
	return 0;
}

/* One SERVER_INFO_DATA answers, carrying the request's number as its token. */
static int take_info(struct conn_reply *r, const struct proto_event *ev)
{
	const struct proto_server_info_data *d = &ev->u.server_info.d;
	struct rd_server_info *out = ((struct info_reply *)r)->out;

	if (d->token != r->request ||
	    copy_text(out->version, ev->u.server_info.version, d->version_len) ||
	    copy_text(out->backend, ev->u.server_info.backend, d->backend_len) ||
	    copy_text(out->backends, ev->u.server_info.backends, d->backends_len))
		return -EPROTO;
	r->result = 0;
	return 0;
}

int rd_server_info(struct rd_conn *c, struct rd_server_info *out)
{
	struct info_reply s = {.out = out};
	struct proto_server_info m = {c->requests + 1};
	int ret;

	if (!out)
		return -EINVAL;
	*out = (struct rd_server_info){0};
	if (c->fatal)
		return c->fatal;
	if (!(c->info.caps & RD_CAPS_SERVER_INFO))
		return -EOPNOTSUPP;
	ret = conn_queue(c, PROTO_SERVER_INFO, 0, &m, sizeof(m), NULL, 0);
	if (ret < 0)
		return ret;
	s.reply = (struct conn_reply){.opcode = PROTO_SERVER_INFO_DATA, .take = take_info};
	ret = events_await(c, &s.reply);
	if (ret < 0)
		*out = (struct rd_server_info){0};
	return ret;
}
