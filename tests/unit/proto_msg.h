/* SPDX-License-Identifier: MIT */
/*
 * Requests for proto's unit tests, written byte by byte from proto.h's
 * layout (not by the encoder under test) into exact-size heap copies, so
 * that sanitizers catch any read past their end, and decoded. Include
 * after check.h.
 */
#ifndef TESTS_PROTO_MSG_H
#define TESTS_PROTO_MSG_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "proto.h"

/* A message of opcode and flags from payload then tail (tail_len bytes, zero-padded to 4). */
struct msg {
	uint8_t *b;
	size_t len;
};

static inline struct msg build(uint16_t opcode, uint16_t flags, const void *payload, size_t len,
			       const void *tail, size_t tail_len)
{
	size_t size = (8 + len + tail_len + 3) / 4 * 4;
	struct msg m = {calloc(1, size ? size : 1), size};
	uint32_t s32 = (uint32_t)size;

	memcpy(m.b, &opcode, 2);
	memcpy(m.b + 2, &flags, 2);
	memcpy(m.b + 4, &s32, 4);
	if (len)
		memcpy(m.b + 8, payload, len);
	if (tail_len)
		memcpy(m.b + 8 + len, tail, tail_len);
	return m;
}

/* Decode m; free it. The error code, and req and why filled. */
static inline enum proto_error decode(struct msg m, struct proto_request *req, const char **why)
{
	enum proto_error e;

	*why = NULL;
	e = proto_decode_request(m.b, m.len, req, why);
	free(m.b);
	return e;
}

/* Decode payload (+ tail) of opcode: its error code, which must carry a reason when it is one. */
static inline enum proto_error code_of(uint16_t opcode, uint16_t flags, const void *payload,
				       size_t len, const void *tail, size_t tail_len)
{
	struct proto_request req;
	const char *why;
	enum proto_error e = decode(build(opcode, flags, payload, len, tail, tail_len), &req, &why);

	CHECK(e == PROTO_ERR_NONE || (why && *why), "%s: refused without a reason",
	      proto_opcode_name(opcode));
	return e;
}

/* The same message with its size field one word less than its bytes (truncated on the wire). */
static inline enum proto_error truncated(uint16_t opcode, const void *payload, size_t len)
{
	struct msg m = build(opcode, 0, payload, len, NULL, 0);
	struct proto_request req;
	const char *why;

	m.len -= 4;
	memcpy(m.b + 4, &(uint32_t){(uint32_t)m.len}, 4);
	return decode(m, &req, &why);
}

#endif
