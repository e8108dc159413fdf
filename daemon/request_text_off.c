// SPDX-License-Identifier: MIT
/*
 * The font and text requests of a daemon built without text (no
 * FreeType, HarfBuzz or fontconfig): refused as requests this daemon does
 * not handle, and WELCOME lacks PROTO_CAPS_TEXT. A client never holds a
 * font here.
 */
#include "request.h"

int request_text_start(struct request_env *env, size_t cache_bytes)
{
	(void)cache_bytes;
	env->text = NULL;
	return 0;
}

void request_text_stop(struct request_env *env)
{
	env->text = NULL;
}

static bool refused(struct client *c, uint16_t opcode)
{
	request_refuse(c, opcode, PROTO_ERR_BAD_OPCODE, "this daemon was built without text");
	return true;
}

bool request_text(const struct request_env *env, struct client *c,
		  const struct proto_request *req)
{
	(void)env;
	switch (req->opcode) {
	case PROTO_FONT_OPEN:
	case PROTO_FONT_MEMFD:
	case PROTO_FONT_CLOSE:
	case PROTO_TEXT_MEASURE:
		return refused(c, req->opcode);
	default:
		return false;
	}
}

bool request_text_draw(const struct request_env *env, struct client *c,
		       const struct proto_request *req)
{
	(void)env;
	return refused(c, req->opcode);
}

uint64_t request_text_bytes(const struct client *c)
{
	(void)c;
	return 0;
}

void request_text_finish(struct client *c)
{
	(void)c;
}
