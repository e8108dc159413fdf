// SPDX-License-Identifier: MIT
/*
 * proto: the SERVER_INFO request and its SERVER_INFO_DATA answer. The
 * request is decoded as written (token) and refused a word short, a word
 * long, truncated and with a flag. The event is written byte by byte from
 * proto.h's layout and decoded with its three texts where they lie; it is
 * refused with a text one byte past PROTO_MAX_INFO_TEXT, lengths near
 * 2^32 (whose sum would wrap in 32 bits), lengths that claim a byte past
 * the message's last word or a word less than it holds, a header alone,
 * and a flag. Each text
 * may be empty.
 */
#include <stdint.h>
#include <string.h>

#include "../check.h"
#include "proto.h"
#include "proto_msg.h"

#define MAXT PROTO_MAX_INFO_TEXT

static void request_is_a_token(void)
{
	struct proto_request req;
	uint8_t longer[8] = {0};
	const char *why;
	uint32_t token = 0xabcdef01u;

	CHECK(decode(build(PROTO_SERVER_INFO, 0, &token, 4, NULL, 0), &req, &why) ==
			      PROTO_ERR_NONE &&
		      req.opcode == PROTO_SERVER_INFO && req.u.server_info.token == token,
	      "SERVER_INFO not decoded as written");
	CHECK(code_of(PROTO_SERVER_INFO, 0, &token, 0, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "SERVER_INFO a word short accepted");
	CHECK(code_of(PROTO_SERVER_INFO, 0, longer, 8, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "SERVER_INFO a word long accepted");
	CHECK(truncated(PROTO_SERVER_INFO, &token, 4) == PROTO_ERR_BAD_SIZE,
	      "SERVER_INFO truncated accepted");
	CHECK(code_of(PROTO_SERVER_INFO, 1, &token, 4, NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "SERVER_INFO took a flag");
	CHECK(!strcmp(proto_opcode_name(PROTO_SERVER_INFO), "server_info") &&
		      !strcmp(proto_opcode_name(PROTO_SERVER_INFO_DATA), "server_info_data"),
	      "opcode names");
}

/* A SERVER_INFO_DATA written field by field: its size, or 0 when it does not fit. */
static size_t put_info(uint8_t *buf, size_t cap, uint16_t flags, uint32_t token,
		       const uint32_t len[3], const char *text, size_t text_len)
{
	size_t size = (8 + 16 + text_len + 3) & ~(size_t)3;
	uint32_t w;

	if (size > cap)
		return 0;
	memset(buf, 0, size);
	w = PROTO_SERVER_INFO_DATA | (uint32_t)flags << 16;
	memcpy(buf, &w, 4);
	w = (uint32_t)size;
	memcpy(buf + 4, &w, 4);
	memcpy(buf + 8, &token, 4);
	memcpy(buf + 12, len, 12);
	memcpy(buf + 24, text, text_len);
	return size;
}

static void event_carries_three_texts(void)
{
	static uint8_t buf[8 + 16 + 3 * MAXT + 8] __attribute__((aligned(8)));
	static char big[3 * MAXT + 4];
	const char *text = "0.1.0mem:64x48mem drm";
	struct proto_event ev;
	size_t n;

	n = put_info(buf, sizeof(buf), 0, 99, (uint32_t[3]){5, 9, 7}, text, 21);
	CHECK(proto_decode_event(buf, n, &ev) == 0 && ev.opcode == PROTO_SERVER_INFO_DATA &&
		      ev.u.server_info.d.token == 99 &&
		      !memcmp(ev.u.server_info.version, "0.1.0", 5) &&
		      !memcmp(ev.u.server_info.backend, "mem:64x48", 9) &&
		      !memcmp(ev.u.server_info.backends, "mem drm", 7),
	      "SERVER_INFO_DATA not decoded as written");
	n = put_info(buf, sizeof(buf), 0, 1, (uint32_t[3]){0, 0, 0}, "", 0);
	CHECK(n == 24 && proto_decode_event(buf, n, &ev) == 0, "empty texts refused");

	memset(big, 'v', sizeof(big));
	n = put_info(buf, sizeof(buf), 0, 1, (uint32_t[3]){MAXT, MAXT, MAXT}, big, 3 * MAXT);
	CHECK(proto_decode_event(buf, n, &ev) == 0, "texts of %u bytes refused", MAXT);
	n = put_info(buf, sizeof(buf), 0, 1, (uint32_t[3]){MAXT + 1, 0, 0}, big, MAXT + 1);
	CHECK(n && proto_decode_event(buf, n, &ev) < 0, "a version past the limit accepted");
	n = put_info(buf, sizeof(buf), 0, 1, (uint32_t[3]){0, MAXT + 1, 0}, big, MAXT + 1);
	CHECK(n && proto_decode_event(buf, n, &ev) < 0, "a backend past the limit accepted");
	n = put_info(buf, sizeof(buf), 0, 1, (uint32_t[3]){0, 0, MAXT + 1}, big, MAXT + 1);
	CHECK(n && proto_decode_event(buf, n, &ev) < 0, "backends past the limit accepted");
	/* 0xfffffffc + 4 + 0 wraps to 0 in 32 bits: an empty message must not match it */
	n = put_info(buf, sizeof(buf), 0, 1, (uint32_t[3]){0xfffffffcu, 4, 0}, "", 0);
	CHECK(proto_decode_event(buf, n, &ev) < 0, "lengths that wrap accepted");
	/* 21 bytes and padding fill 24; 25 would need another word */
	n = put_info(buf, sizeof(buf), 0, 1, (uint32_t[3]){5, 9, 11}, text, 21);
	CHECK(proto_decode_event(buf, n, &ev) < 0, "texts a byte past the message accepted");
	n = put_info(buf, sizeof(buf), 0, 1, (uint32_t[3]){5, 9, 2}, text, 21);
	CHECK(proto_decode_event(buf, n, &ev) < 0, "texts a word short of the message accepted");
	n = put_info(buf, sizeof(buf), 1, 1, (uint32_t[3]){5, 9, 7}, text, 21);
	CHECK(proto_decode_event(buf, n, &ev) < 0, "a flag accepted");
	n = proto_encode(buf, sizeof(buf), PROTO_SERVER_INFO_DATA, 0, NULL, 0, NULL, 0);
	CHECK(proto_decode_event(buf, n, &ev) < 0, "a header alone accepted");
	n = proto_encode(buf, sizeof(buf), PROTO_SERVER_INFO_DATA, 0, &(uint32_t[4]){1, 5, 9, 7},
			 16, text, 21);
	CHECK(n == 48 && proto_decode_event(buf, n, &ev) == 0 &&
		      !memcmp(ev.u.server_info.backends, "mem drm", 7),
	      "proto_encode's SERVER_INFO_DATA does not decode to what was encoded");
}

int main(void)
{
	RUN(request_is_a_token);
	RUN(event_carries_three_texts);
	return check_done();
}
