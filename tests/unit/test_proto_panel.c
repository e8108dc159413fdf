// SPDX-License-Identifier: MIT
/*
 * proto: SUBSCRIBE, BLANK, SET_BRIGHTNESS and the INPUT and POWER events.
 * Payloads are written byte by byte, little-endian at the offsets
 * proto.h's comments give (not through its structs), into exact-size heap
 * copies (proto_msg.h), and decoded: every valid value decodes to what was
 * written; every value past its bound is refused (unknown subscribe bits
 * one by one, blank 2, brightness 101 up to 0xffffffff, INPUT pressed 2
 * and a name without its NUL, POWER blanked 2, brightness 101 and
 * 0xfffffffe, an unknown reason, reserved set), and so are a word short,
 * a word long, a size truncated on the wire and flags an opcode does not
 * define. Then proto_encode's messages decode to what was encoded.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "proto.h"
#include "proto_msg.h"

_Static_assert(sizeof(struct proto_subscribe) == 4 && sizeof(struct proto_blank) == 4 &&
		       sizeof(struct proto_set_brightness) == 4,
	       "request layouts");
_Static_assert(sizeof(struct proto_input) == 32 && sizeof(struct proto_power) == 16,
	       "event layouts");

static void put32(uint8_t *b, size_t off, uint32_t v)
{
	for (int i = 0; i < 4; i++)
		b[off + i] = (uint8_t)(v >> (8 * i));
}

static void put64(uint8_t *b, size_t off, uint64_t v)
{
	for (int i = 0; i < 8; i++)
		b[off + i] = (uint8_t)(v >> (8 * i));
}

/* A one-word request: its code; a valid one decoded into *req. */
static enum proto_error word_request(uint16_t op, uint32_t v, struct proto_request *req)
{
	uint8_t p[4];
	const char *why;
	enum proto_error e;

	put32(p, 0, v);
	e = decode(build(op, 0, p, 4, NULL, 0), req, &why);
	CHECK(e == PROTO_ERR_NONE || (why && *why), "%s %u refused without a reason",
	      proto_opcode_name(op), v);
	return e;
}

/* A one-word request refuses a word short, a word long, a truncated size and PROTO_F64. */
static void word_request_sizes(uint16_t op, uint32_t valid)
{
	uint8_t p[8] = {0};

	put32(p, 0, valid);
	CHECK(code_of(op, 0, p, 0, NULL, 0) == PROTO_ERR_BAD_SIZE, "%s without its word",
	      proto_opcode_name(op));
	CHECK(code_of(op, 0, p, 8, NULL, 0) == PROTO_ERR_BAD_SIZE, "%s a word long",
	      proto_opcode_name(op));
	CHECK(truncated(op, p, 4) == PROTO_ERR_BAD_SIZE, "%s truncated", proto_opcode_name(op));
	CHECK(code_of(op, PROTO_F64, p, 4, NULL, 0) == PROTO_ERR_BAD_VALUE, "%s took PROTO_F64",
	      proto_opcode_name(op));
	CHECK(code_of(op, 1, p, 4, NULL, 0) == PROTO_ERR_BAD_VALUE, "%s took flag 1",
	      proto_opcode_name(op));
}

static void subscribe_bits(void)
{
	struct proto_request req;
	int good = 0;

	for (uint32_t v = 0; v <= PROTO_SUBSCRIBE_ALL; v++)
		good += word_request(PROTO_SUBSCRIBE, v, &req) == PROTO_ERR_NONE &&
			req.opcode == PROTO_SUBSCRIBE && req.u.subscribe.events == v;
	CHECK(good == 4, "%d of the 4 sets of known bits decoded as written", good);
	CHECK(PROTO_SUBSCRIBE_ALL == (PROTO_SUBSCRIBE_INPUT | PROTO_SUBSCRIBE_POWER),
	      "ALL is not INPUT | POWER");
	good = 0;
	for (int b = 2; b < 32; b++)
		good += word_request(PROTO_SUBSCRIBE, PROTO_SUBSCRIBE_ALL | 1u << b, &req) ==
			PROTO_ERR_BAD_VALUE;
	CHECK(good == 30, "%d of 30 unknown bits refused beside the known ones", good);
	CHECK(word_request(PROTO_SUBSCRIBE, 0xffffffffu, &req) == PROTO_ERR_BAD_VALUE,
	      "every bit accepted");
	word_request_sizes(PROTO_SUBSCRIBE, PROTO_SUBSCRIBE_ALL);
}

static void blank_values(void)
{
	static const uint32_t bad[] = {2, 3, 0x100, 0x80000000u, 0xffffffffu};
	struct proto_request req;

	for (uint32_t v = 0; v < 2; v++)
		CHECK(word_request(PROTO_BLANK, v, &req) == PROTO_ERR_NONE &&
			      req.opcode == PROTO_BLANK && req.u.blank.blank == v,
		      "blank %u not decoded", v);
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++)
		CHECK(word_request(PROTO_BLANK, bad[i], &req) == PROTO_ERR_BAD_VALUE,
		      "blank %u accepted", bad[i]);
	word_request_sizes(PROTO_BLANK, 1);
}

static void brightness_values(void)
{
	static const uint32_t bad[] = {101,  102,	  255,	       256,
				       1000, 0x80000000u, 0xfffffffeu, PROTO_BRIGHTNESS_NONE};
	struct proto_request req;
	int good = 0;

	for (uint32_t v = 0; v <= 100; v++)
		good += word_request(PROTO_SET_BRIGHTNESS, v, &req) == PROTO_ERR_NONE &&
			req.opcode == PROTO_SET_BRIGHTNESS && req.u.set_brightness.percent == v;
	CHECK(good == 101, "%d of 0 .. 100 decoded as written", good);
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++)
		CHECK(word_request(PROTO_SET_BRIGHTNESS, bad[i], &req) == PROTO_ERR_BAD_VALUE,
		      "brightness %u accepted", bad[i]);
	word_request_sizes(PROTO_SET_BRIGHTNESS, 100);
}

/* An INPUT event's payload: button @0, pressed @4, time_ns @8, name @16 (16 bytes). */
static void input_payload(uint8_t p[32], uint32_t button, uint32_t pressed, uint64_t t,
			  const char *name)
{
	memset(p, 0, 32);
	put32(p, 0, button);
	put32(p, 4, pressed);
	put64(p, 8, t);
	memcpy(p + 16, name, strlen(name));
}

/* Decode an event of payload (len bytes) and flags: 0 or -EPROTO. */
static int event_of(uint16_t op, uint16_t flags, const uint8_t *payload, size_t len,
		    struct proto_event *ev)
{
	struct msg m = build(op, flags, payload, len, NULL, 0);
	int ret = proto_decode_event(m.b, m.len, ev);

	free(m.b);
	return ret;
}

/* A message whose size field says one word less than the payload it was built with. */
static int event_truncated(uint16_t op, const uint8_t *payload, size_t len)
{
	struct msg m = build(op, 0, payload, len, NULL, 0);
	struct proto_event ev;
	int ret;

	m.len -= 4;
	put32(m.b, 4, (uint32_t)m.len);
	ret = proto_decode_event(m.b, m.len, &ev);
	free(m.b);
	return ret;
}

/* An event of a fixed payload refuses a word short, a word long, truncation and every flag. */
static void event_sizes(uint16_t op, const uint8_t *valid, size_t len)
{
	uint8_t longer[64] = {0};
	struct proto_event ev;
	int good = 0;

	memcpy(longer, valid, len);
	CHECK(event_of(op, 0, valid, len - 4, &ev) < 0, "%s a word short", proto_opcode_name(op));
	CHECK(event_of(op, 0, longer, len + 4, &ev) < 0, "%s a word long", proto_opcode_name(op));
	CHECK(event_of(op, 0, valid, 0, &ev) < 0, "%s empty", proto_opcode_name(op));
	CHECK(event_truncated(op, valid, len) < 0, "%s truncated", proto_opcode_name(op));
	for (int b = 0; b < 16; b++)
		good += event_of(op, (uint16_t)(1u << b), valid, len, &ev) < 0;
	CHECK(good == 16, "%s: %d of 16 flags refused", proto_opcode_name(op), good);
}

static void input_event_fields(void)
{
	const char *names[] = {"", "a", "ok", "gpio-btn_A", "fifteen-chars-x"};
	struct proto_event ev;
	uint8_t p[32];
	int good = 0;

	for (size_t i = 0; i < sizeof(names) / sizeof(names[0]); i++) {
		for (uint32_t pressed = 0; pressed < 2; pressed++) {
			uint64_t t = 0x0123456789abcdefull + i + pressed;
			uint32_t button = (uint32_t)(i * 0x01010101u) + pressed;

			input_payload(p, button, pressed, t, names[i]);
			good += event_of(PROTO_INPUT, 0, p, 32, &ev) == 0 &&
				ev.opcode == PROTO_INPUT && ev.u.input.button == button &&
				ev.u.input.pressed == pressed && ev.u.input.time_ns == t &&
				!strcmp(ev.u.input.name, names[i]) &&
				ev.u.input.name[PROTO_INPUT_NAME - 1] == '\0';
		}
	}
	CHECK(good == 10, "%d of 10 INPUT events decoded as written", good);
	input_payload(p, 0xffffffffu, 1, UINT64_MAX, "x");
	CHECK(event_of(PROTO_INPUT, 0, p, 32, &ev) == 0 && ev.u.input.button == 0xffffffffu &&
		      ev.u.input.time_ns == UINT64_MAX,
	      "the largest button and time refused or changed");
	event_sizes(PROTO_INPUT, p, 32);
}

static void input_event_refusals(void)
{
	static const uint32_t bad_pressed[] = {2, 3, 0x100, 0x80000000u, 0xffffffffu};
	struct proto_event ev;
	uint8_t p[32];

	for (size_t i = 0; i < sizeof(bad_pressed) / sizeof(bad_pressed[0]); i++) {
		input_payload(p, 0, bad_pressed[i], 1, "ok");
		CHECK(event_of(PROTO_INPUT, 0, p, 32, &ev) < 0, "pressed %u accepted",
		      bad_pressed[i]);
	}
	/* sixteen bytes of name: no NUL at all */
	input_payload(p, 0, 1, 1, "sixteen-chars-xy");
	CHECK(event_of(PROTO_INPUT, 0, p, 32, &ev) < 0, "a name without NUL accepted");
	/* a NUL early does not excuse the last byte */
	input_payload(p, 0, 1, 1, "ok");
	p[16 + 15] = 'z';
	CHECK(event_of(PROTO_INPUT, 0, p, 32, &ev) < 0, "a name whose last byte is not NUL");
	for (int k = 0; k < 15; k++) {
		input_payload(p, 0, 1, 1, "");
		p[16 + k] = 'q';
		CHECK(event_of(PROTO_INPUT, 0, p, 32, &ev) == 0, "a name byte %d set refused", k);
	}
}

/* A POWER event's payload: blanked @0, brightness @4, reason @8, reserved @12. */
static void power_payload(uint8_t p[16], uint32_t blanked, uint32_t brightness, uint32_t reason,
			  uint32_t reserved)
{
	put32(p, 0, blanked);
	put32(p, 4, brightness);
	put32(p, 8, reason);
	put32(p, 12, reserved);
}

static void power_event_fields(void)
{
	struct proto_event ev;
	uint8_t p[16];
	int good = 0, n = 0;

	for (uint32_t blanked = 0; blanked < 2; blanked++) {
		for (uint32_t b = 0; b <= 101; b++) {
			uint32_t bright = b == 101 ? PROTO_BRIGHTNESS_NONE : b;

			for (uint32_t r = 0; r < PROTO_POWER_REASON_COUNT; r++, n++) {
				power_payload(p, blanked, bright, r, 0);
				good += event_of(PROTO_POWER, 0, p, 16, &ev) == 0 &&
					ev.opcode == PROTO_POWER && ev.u.power.blanked == blanked &&
					ev.u.power.brightness == bright && ev.u.power.reason == r &&
					ev.u.power.reserved == 0;
			}
		}
	}
	CHECK(good == n && n == 2 * 102 * 3, "%d of %d POWER events decoded as written", good, n);
	power_payload(p, 1, 40, PROTO_POWER_IDLE, 0);
	event_sizes(PROTO_POWER, p, 16);
}

static void power_event_refusals(void)
{
	static const uint32_t bad_bright[] = {101, 102, 255, 0x80000000u, 0xfffffffeu};
	static const uint32_t bad_bool[] = {2, 0x100, 0xffffffffu};
	struct proto_event ev;
	uint8_t p[16];

	for (size_t i = 0; i < sizeof(bad_bright) / sizeof(bad_bright[0]); i++) {
		power_payload(p, 0, bad_bright[i], PROTO_POWER_REQUEST, 0);
		CHECK(event_of(PROTO_POWER, 0, p, 16, &ev) < 0, "brightness %u accepted",
		      bad_bright[i]);
	}
	for (size_t i = 0; i < sizeof(bad_bool) / sizeof(bad_bool[0]); i++) {
		power_payload(p, bad_bool[i], 50, PROTO_POWER_REQUEST, 0);
		CHECK(event_of(PROTO_POWER, 0, p, 16, &ev) < 0, "blanked %u accepted", bad_bool[i]);
	}
	for (uint32_t r = PROTO_POWER_REASON_COUNT; r < PROTO_POWER_REASON_COUNT + 3; r++) {
		power_payload(p, 0, 50, r, 0);
		CHECK(event_of(PROTO_POWER, 0, p, 16, &ev) < 0, "reason %u accepted", r);
	}
	power_payload(p, 0, 50, 0xffffffffu, 0);
	CHECK(event_of(PROTO_POWER, 0, p, 16, &ev) < 0, "reason 0xffffffff accepted");
	for (int b = 0; b < 32; b++) {
		power_payload(p, 0, 50, PROTO_POWER_WAKE, 1u << b);
		CHECK(event_of(PROTO_POWER, 0, p, 16, &ev) < 0, "reserved bit %d accepted", b);
	}
}

/* What proto_encode makes of the structs decodes to them, requests and events alike. */
static void encode_decode_round_trip(void)
{
	uint32_t buf[16];
	struct proto_subscribe s = {PROTO_SUBSCRIBE_POWER};
	struct proto_blank b = {1};
	struct proto_set_brightness sb = {77};
	struct proto_input in = {3, 1, 987654321, "menu"};
	struct proto_power pw = {0, PROTO_BRIGHTNESS_NONE, PROTO_POWER_WAKE, 0};
	struct proto_request req;
	struct proto_event ev;
	const char *why;
	size_t n;

	n = proto_encode(buf, sizeof(buf), PROTO_SUBSCRIBE, 0, &s, sizeof(s), NULL, 0);
	CHECK(n == 12 && proto_decode_request(buf, n, &req, &why) == PROTO_ERR_NONE &&
		      req.u.subscribe.events == PROTO_SUBSCRIBE_POWER,
	      "SUBSCRIBE round trip");
	n = proto_encode(buf, sizeof(buf), PROTO_BLANK, 0, &b, sizeof(b), NULL, 0);
	CHECK(n == 12 && proto_decode_request(buf, n, &req, &why) == PROTO_ERR_NONE &&
		      req.u.blank.blank == 1,
	      "BLANK round trip");
	n = proto_encode(buf, sizeof(buf), PROTO_SET_BRIGHTNESS, 0, &sb, sizeof(sb), NULL, 0);
	CHECK(n == 12 && proto_decode_request(buf, n, &req, &why) == PROTO_ERR_NONE &&
		      req.u.set_brightness.percent == 77,
	      "SET_BRIGHTNESS round trip");
	n = proto_encode(buf, sizeof(buf), PROTO_INPUT, 0, &in, sizeof(in), NULL, 0);
	CHECK(n == 40 && proto_decode_event(buf, n, &ev) == 0 &&
		      !memcmp(&ev.u.input, &in, sizeof(in)),
	      "INPUT round trip");
	n = proto_encode(buf, sizeof(buf), PROTO_POWER, 0, &pw, sizeof(pw), NULL, 0);
	CHECK(n == 24 && proto_decode_event(buf, n, &ev) == 0 &&
		      !memcmp(&ev.u.power, &pw, sizeof(pw)),
	      "POWER round trip");
	CHECK(!strcmp(proto_opcode_name(PROTO_SUBSCRIBE), "subscribe") &&
		      !strcmp(proto_opcode_name(PROTO_BLANK), "blank") &&
		      !strcmp(proto_opcode_name(PROTO_SET_BRIGHTNESS), "set_brightness") &&
		      !strcmp(proto_opcode_name(PROTO_INPUT), "input") &&
		      !strcmp(proto_opcode_name(PROTO_POWER), "power"),
	      "opcode names");
}

int main(void)
{
	RUN(subscribe_bits);
	RUN(blank_values);
	RUN(brightness_values);
	RUN(input_event_fields);
	RUN(input_event_refusals);
	RUN(power_event_fields);
	RUN(power_event_refusals);
	RUN(encode_decode_round_trip);
	return check_done();
}
