// SPDX-License-Identifier: MIT
/*
 * proto: SET_STENCIL, CLEAR_STENCIL, SET_MASK, CLEAR_MASK,
 * SET_COLOR_WRITE, ACCUM, MOTION (float32 and float64), FLOOD, STATS and
 * the STATS_DATA event. Messages are written byte by byte from proto.h's
 * layout (proto_msg.h) and decoded from exact-size heap copies: each
 * decoded valid with its fields as written, then with every field out of
 * range on each side of its bound (enums one past their count, booleans
 * 2, reserved bytes 1, samples 0 and 257, NaN and Inf in every double of
 * the motion, scales 0 and below, connectivity 5, tolerance 256), a word
 * short, a word long and truncated on the wire; every refusal comes with
 * a reason. Then proto_encode's messages decode to what was encoded.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "proto.h"
#include "proto_msg.h"

/* The sizes a fixed-size request must have: a word short and long are refused. */
static void sizes_are_exact(uint16_t opcode, const void *payload, size_t len)
{
	uint8_t longer[64] = {0};

	memcpy(longer, payload, len);
	CHECK(code_of(opcode, 0, payload, len - 4, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "%s a word short accepted", proto_opcode_name(opcode));
	CHECK(code_of(opcode, 0, longer, len + 4, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "%s a word long accepted", proto_opcode_name(opcode));
	CHECK(truncated(opcode, payload, len) == PROTO_ERR_BAD_SIZE, "%s truncated accepted",
	      proto_opcode_name(opcode));
	CHECK(code_of(opcode, PROTO_F64, payload, len, NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "%s took PROTO_F64", proto_opcode_name(opcode));
}

static void set_stencil_fields_and_refusals(void)
{
	struct proto_set_stencil ok = {1,
				       PROTO_DEPTH_EQUAL,
				       7,
				       0x0f,
				       0xf0,
				       0,
				       PROTO_STENCIL_INVERT,
				       PROTO_STENCIL_DECR_WRAP,
				       0};
	struct proto_set_stencil b;
	struct proto_request req;
	const char *why;

	CHECK(decode(build(PROTO_SET_STENCIL, 0, &ok, sizeof(ok), NULL, 0), &req, &why) ==
		      PROTO_ERR_NONE,
	      "valid SET_STENCIL refused: %s", why ? why : "");
	CHECK(req.opcode == PROTO_SET_STENCIL && req.u.set_stencil.enable == 1 &&
		      req.u.set_stencil.func == PROTO_DEPTH_EQUAL && req.u.set_stencil.ref == 7 &&
		      req.u.set_stencil.mask == 0x0f && req.u.set_stencil.write_mask == 0xf0 &&
		      req.u.set_stencil.op_fail == PROTO_STENCIL_INVERT &&
		      req.u.set_stencil.op_pass == PROTO_STENCIL_DECR_WRAP,
	      "SET_STENCIL fields not as written");
	for (uint32_t f = 0; f < PROTO_DEPTH_FUNC_COUNT; f++) {
		b = ok, b.func = f;
		CHECK(code_of(PROTO_SET_STENCIL, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_NONE,
		      "func %u refused", f);
	}
	b = ok, b.enable = 0;
	CHECK(code_of(PROTO_SET_STENCIL, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_NONE, "enable 0");
	b = ok, b.enable = 2;
	CHECK(code_of(PROTO_SET_STENCIL, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "enable 2 accepted");
	b = ok, b.func = PROTO_DEPTH_FUNC_COUNT;
	CHECK(code_of(PROTO_SET_STENCIL, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "func past the count accepted");
	b = ok, b.op_fail = PROTO_STENCIL_OP_COUNT;
	CHECK(code_of(PROTO_SET_STENCIL, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "op_fail past the count accepted");
	b = ok, b.op_pass = PROTO_STENCIL_OP_COUNT;
	CHECK(code_of(PROTO_SET_STENCIL, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "op_pass past the count accepted");
	b = ok, b.reserved = 1;
	CHECK(code_of(PROTO_SET_STENCIL, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "reserved byte 1 accepted");
	b = ok, b.reserved2 = 0x8000;
	CHECK(code_of(PROTO_SET_STENCIL, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "reserved2 set accepted");
	sizes_are_exact(PROTO_SET_STENCIL, &ok, sizeof(ok));
}

/* CLEAR_STENCIL and CLEAR_MASK take 0 .. 255 and nothing past it. */
static void clear_values_are_bytes(void)
{
	static const uint16_t ops[] = {PROTO_CLEAR_STENCIL, PROTO_CLEAR_MASK};
	struct proto_request req;
	const char *why;

	for (int i = 0; i < 2; i++) {
		uint32_t v = 255;

		CHECK(decode(build(ops[i], 0, &v, 4, NULL, 0), &req, &why) == PROTO_ERR_NONE &&
			      req.u.clear_stencil.value == 255,
		      "%s 255 not decoded", proto_opcode_name(ops[i]));
		v = 0;
		CHECK(code_of(ops[i], 0, &v, 4, NULL, 0) == PROTO_ERR_NONE, "%s 0 refused",
		      proto_opcode_name(ops[i]));
		for (uint32_t bad = 256; bad; bad = bad < 0x80000000u ? bad * 2 : 0)
			CHECK(code_of(ops[i], 0, &bad, 4, NULL, 0) == PROTO_ERR_BAD_VALUE,
			      "%s %u accepted", proto_opcode_name(ops[i]), bad);
		v = 1;
		sizes_are_exact(ops[i], &v, 4);
	}
}

static void set_mask_and_color_write(void)
{
	struct proto_set_mask ok = {1, 1, PROTO_MASK_SUBTRACT}, b;
	struct proto_request req;
	const char *why;
	uint32_t cw;

	CHECK(decode(build(PROTO_SET_MASK, 0, &ok, sizeof(ok), NULL, 0), &req, &why) ==
			      PROTO_ERR_NONE &&
		      req.u.set_mask.use == 1 && req.u.set_mask.write == 1 &&
		      req.u.set_mask.op == PROTO_MASK_SUBTRACT,
	      "SET_MASK not decoded as written");
	b = ok, b.use = 2;
	CHECK(code_of(PROTO_SET_MASK, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "use 2 accepted");
	b = ok, b.write = 2;
	CHECK(code_of(PROTO_SET_MASK, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "write 2 accepted");
	b = ok, b.op = PROTO_MASK_OP_COUNT;
	CHECK(code_of(PROTO_SET_MASK, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "op past the count accepted");
	b = (struct proto_set_mask){0, 0, 0};
	CHECK(code_of(PROTO_SET_MASK, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_NONE,
	      "all 0 refused");
	sizes_are_exact(PROTO_SET_MASK, &ok, sizeof(ok));

	for (cw = 0; cw < 2; cw++)
		CHECK(decode(build(PROTO_SET_COLOR_WRITE, 0, &cw, 4, NULL, 0), &req, &why) ==
				      PROTO_ERR_NONE &&
			      req.u.set_color_write.enable == cw,
		      "colour write %u not decoded", cw);
	cw = 2;
	CHECK(code_of(PROTO_SET_COLOR_WRITE, 0, &cw, 4, NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "colour write 2 accepted");
	cw = 0xffffffffu;
	CHECK(code_of(PROTO_SET_COLOR_WRITE, 0, &cw, 4, NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "colour write ~0 accepted");
	cw = 1;
	sizes_are_exact(PROTO_SET_COLOR_WRITE, &cw, 4);
}

static void accum_ops_and_values(void)
{
	struct proto_accum ok = {PROTO_ACCUM_RETURN, 0.25f}, b;
	struct proto_request req;
	const char *why;
	const float bad[] = {NAN, INFINITY, -INFINITY};

	CHECK(decode(build(PROTO_ACCUM, 0, &ok, sizeof(ok), NULL, 0), &req, &why) ==
			      PROTO_ERR_NONE &&
		      req.u.accum.op == PROTO_ACCUM_RETURN && req.u.accum.value == 0.25f,
	      "ACCUM not decoded as written");
	for (uint32_t op = 0; op < PROTO_ACCUM_OP_COUNT; op++) {
		b = ok, b.op = op, b.value = -1e30f;
		CHECK(code_of(PROTO_ACCUM, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_NONE,
		      "op %u with a large finite value refused", op);
	}
	b = ok, b.op = PROTO_ACCUM_OP_COUNT;
	CHECK(code_of(PROTO_ACCUM, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "op past the count accepted");
	for (int i = 0; i < 3; i++) {
		b = ok, b.value = bad[i];
		CHECK(code_of(PROTO_ACCUM, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
		      "value %g accepted", (double)bad[i]);
	}
	sizes_are_exact(PROTO_ACCUM, &ok, sizeof(ok));
}

/* A MOTION of m and a triangle (float64 points with f64) as written on the wire. */
static struct msg motion_msg(const struct proto_motion *m, bool f64, uint32_t count_written)
{
	uint8_t tail[4 + 3 * 16];
	const double p[6] = {10.5, 20, 30, 20.25, 15, 40};
	size_t n = 4;

	memcpy(tail, &count_written, 4);
	for (int i = 0; i < 6; i++) {
		float f = (float)p[i];

		memcpy(tail + n, f64 ? (const void *)&p[i] : (const void *)&f, f64 ? 8 : 4);
		n += f64 ? 8 : 4;
	}
	return build(PROTO_MOTION, f64 ? PROTO_F64 : 0, m, sizeof(*m), tail, n);
}

static enum proto_error motion_code(const struct proto_motion *m, bool f64)
{
	struct proto_request req;
	const char *why;
	enum proto_error e = decode(motion_msg(m, f64, 3), &req, &why);

	CHECK(e == PROTO_ERR_NONE || (why && *why), "MOTION refused without a reason");
	return e;
}

static const struct proto_motion motion_ok = {
	16, PROTO_TIME_STOCHASTIC, 99, 1, 20, 30, {1, 2, 0.5, 1}, {-3, 4, -2, 0.125}};

static void motion_decodes_its_poses_and_polygon(void)
{
	for (int f64 = 0; f64 < 2; f64++) {
		struct msg w = motion_msg(&motion_ok, f64, 3);
		struct proto_request req;
		const char *why = NULL;
		struct proto_point64 p;

		/* the polygon points into the message: kept until read */
		CHECK(proto_decode_request(w.b, w.len, &req, &why) == PROTO_ERR_NONE,
		      "valid MOTION refused: %s", why ? why : "");
		CHECK(req.u.motion.m.samples == 16 &&
			      req.u.motion.m.time == PROTO_TIME_STOCHASTIC &&
			      req.u.motion.m.seed == 99 && req.u.motion.m.pivot_x == 20 &&
			      req.u.motion.m.pivot_y == 30 && req.u.motion.m.from.angle == 0.5 &&
			      req.u.motion.m.to.tx == -3 && req.u.motion.m.to.scale == 0.125,
		      "MOTION's motion not as written");
		p = proto_points_get(req.u.motion.poly.pts, proto_request_f64(&req), 1);
		CHECK(req.u.motion.poly.ncontours == 1 && req.u.motion.poly.npoints == 3 &&
			      req.u.motion.poly.counts[0] == 3 && p.x == 30 && p.y == 20.25,
		      "MOTION's polygon not as written (f64 %d)", f64);
		free(w.b);
	}
}

static void motion_refusals(void)
{
	const double bad[] = {NAN, INFINITY, -INFINITY};
	struct proto_motion m;
	struct proto_request req;
	const char *why;

	for (int f64 = 0; f64 < 2; f64++) {
		uint32_t ns[] = {1, 256};

		for (int i = 0; i < 2; i++) {
			m = motion_ok, m.samples = ns[i];
			CHECK(motion_code(&m, f64) == PROTO_ERR_NONE, "samples %u refused", ns[i]);
		}
		m = motion_ok, m.samples = 0;
		CHECK(motion_code(&m, f64) == PROTO_ERR_BAD_VALUE, "samples 0 accepted");
		m = motion_ok, m.samples = PROTO_MAX_TIME_SAMPLES + 1;
		CHECK(motion_code(&m, f64) == PROTO_ERR_BAD_VALUE, "samples 257 accepted");
		m = motion_ok, m.samples = 0xffffffffu;
		CHECK(motion_code(&m, f64) == PROTO_ERR_BAD_VALUE, "samples ~0 accepted");
		m = motion_ok, m.time = PROTO_TIME_COUNT;
		CHECK(motion_code(&m, f64) == PROTO_ERR_BAD_VALUE, "time past the count accepted");
		/* every double of the motion, each NaN and +-Inf */
		for (size_t k = 0; k < 10; k++) {
			for (int j = 0; j < 3; j++) {
				double *field[10] = {&m.pivot_x, &m.pivot_y,	&m.from.tx,
						     &m.from.ty, &m.from.angle, &m.from.scale,
						     &m.to.tx,	 &m.to.ty,	&m.to.angle,
						     &m.to.scale};

				m = motion_ok;
				*field[k] = bad[j];
				CHECK(motion_code(&m, f64) == PROTO_ERR_BAD_VALUE,
				      "double %zu of the motion %g accepted", k, bad[j]);
			}
		}
		for (int to = 0; to < 2; to++) {
			const double scales[] = {0, -0.0, -1, -1e300};

			for (int j = 0; j < 4; j++) {
				m = motion_ok;
				(to ? &m.to : &m.from)->scale = scales[j];
				CHECK(motion_code(&m, f64) == PROTO_ERR_BAD_VALUE,
				      "scale %g accepted", scales[j]);
			}
		}
		m = motion_ok, m.from.scale = 1e-300, m.to.angle = 1e300;
		CHECK(motion_code(&m, f64) == PROTO_ERR_NONE, "tiny scale, huge angle refused");
		/* the counts and points against the payload */
		CHECK(decode(motion_msg(&motion_ok, f64, 4), &req, &why) == PROTO_ERR_BAD_SIZE,
		      "a count past the points accepted");
		CHECK(decode(motion_msg(&motion_ok, f64, 2), &req, &why) == PROTO_ERR_BAD_SIZE,
		      "a count short of the points accepted");
		/* the second count is the first point's x, read as a u32 */
		m = motion_ok, m.ncontours = 2;
		CHECK(motion_code(&m, f64) == (f64 ? PROTO_ERR_BAD_SIZE : PROTO_ERR_LIMIT),
		      "ncontours past the counts accepted");
		m = motion_ok, m.ncontours = PROTO_MAX_CONTOURS + 1;
		CHECK(motion_code(&m, f64) == PROTO_ERR_LIMIT, "too many contours accepted");
		CHECK(decode(motion_msg(&motion_ok, f64, 0x80000000u), &req, &why) ==
			      PROTO_ERR_LIMIT,
		      "a count over PROTO_MAX_POINTS accepted");
	}
	CHECK(code_of(PROTO_MOTION, 0, &motion_ok, sizeof(motion_ok) - 4, NULL, 0) ==
		      PROTO_ERR_BAD_SIZE,
	      "a motion cut short accepted");
	{
		struct msg w = motion_msg(&motion_ok, false, 3);

		w.len -= 4; /* the last word lost on the wire: the size field no longer matches */
		CHECK(proto_decode_request(w.b, w.len, &req, &why) != PROTO_ERR_NONE,
		      "a truncated MOTION accepted");
		free(w.b);
	}
}

static void motion_point_not_finite(void)
{
	struct proto_motion m = motion_ok;
	float tail[7];
	uint32_t one = 3;

	memcpy(tail, &one, 4);
	for (int i = 0; i < 6; i++)
		tail[i + 1] = 5.0f * (float)i;
	tail[4] = NAN;
	CHECK(code_of(PROTO_MOTION, 0, &m, sizeof(m), tail, sizeof(tail)) == PROTO_ERR_BAD_VALUE,
	      "a NaN point accepted");
	tail[4] = -INFINITY;
	CHECK(code_of(PROTO_MOTION, 0, &m, sizeof(m), tail, sizeof(tail)) == PROTO_ERR_BAD_VALUE,
	      "an Inf point accepted");
}

static void flood_fields_and_refusals(void)
{
	struct proto_flood ok = {-5, 1 << 30, PROTO_FLOOD_BOUNDARY, 8, 0x80ff0000u, 255}, b;
	struct proto_request req;
	const char *why;

	CHECK(decode(build(PROTO_FLOOD, 0, &ok, sizeof(ok), NULL, 0), &req, &why) ==
			      PROTO_ERR_NONE &&
		      req.u.flood.x == -5 && req.u.flood.y == 1 << 30 &&
		      req.u.flood.mode == PROTO_FLOOD_BOUNDARY && req.u.flood.connectivity == 8 &&
		      req.u.flood.boundary == 0x80ff0000u && req.u.flood.tolerance == 255,
	      "FLOOD not decoded as written (a seed anywhere is valid)");
	b = ok, b.connectivity = 4, b.mode = PROTO_FLOOD_SEED, b.tolerance = 0;
	CHECK(code_of(PROTO_FLOOD, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_NONE,
	      "4-connected seed fill refused");
	for (uint32_t c = 0; c < 10; c++) {
		if (c == 4 || c == 8)
			continue;
		b = ok, b.connectivity = c;
		CHECK(code_of(PROTO_FLOOD, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
		      "connectivity %u accepted", c);
	}
	b = ok, b.tolerance = 256;
	CHECK(code_of(PROTO_FLOOD, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "tolerance 256 accepted");
	b = ok, b.mode = PROTO_FLOOD_MODE_COUNT;
	CHECK(code_of(PROTO_FLOOD, 0, &b, sizeof(b), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "mode past the count accepted");
	sizes_are_exact(PROTO_FLOOD, &ok, sizeof(ok));
}

static void stats_request_and_event(void)
{
	struct proto_stats_data d = {0xfeedu, 800,    480,     3,	 3072000,  1536000,
				     384000,  384000, 6144000, 1u << 20, 12345678, 64u << 20};
	uint8_t buf[256] __attribute__((aligned(8)));
	struct proto_request req;
	struct proto_event ev;
	const char *why;
	uint32_t token = 77;
	size_t n;

	CHECK(decode(build(PROTO_STATS, 0, &token, 4, NULL, 0), &req, &why) == PROTO_ERR_NONE &&
		      req.u.stats.token == 77,
	      "STATS not decoded as written");
	sizes_are_exact(PROTO_STATS, &token, 4);

	n = proto_encode(buf, sizeof(buf), PROTO_STATS_DATA, 0, &d, sizeof(d), NULL, 0);
	CHECK(n == 8 + sizeof(d), "STATS_DATA encoded in %zu bytes", n);
	CHECK(proto_decode_event(buf, n, &ev) == 0 && ev.opcode == PROTO_STATS_DATA &&
		      memcmp(&ev.u.stats, &d, sizeof(d)) == 0,
	      "STATS_DATA does not decode to what was encoded");
	n = proto_encode(buf, sizeof(buf), PROTO_STATS_DATA, 0, &d, sizeof(d) - 8, NULL, 0);
	CHECK(proto_decode_event(buf, n, &ev) < 0, "a short STATS_DATA accepted");
	n = proto_encode(buf, sizeof(buf), PROTO_STATS_DATA, 0, &d, sizeof(d), &token, 4);
	CHECK(proto_decode_event(buf, n, &ev) < 0, "a long STATS_DATA accepted");
}

/* Every new request through proto_encode decodes to its payload. */
static void encode_decode_round_trip(void)
{
	static uint8_t buf[512] __attribute__((aligned(8)));
	struct proto_set_stencil st = {1,
				       PROTO_DEPTH_GEQUAL,
				       200,
				       0xfe,
				       0x7f,
				       0,
				       PROTO_STENCIL_INCR,
				       PROTO_STENCIL_REPLACE,
				       0};
	struct proto_set_mask mk = {0, 1, PROTO_MASK_UNION};
	struct proto_accum ac = {PROTO_ACCUM_MULT, -0.5f};
	struct proto_flood fl = {3, 4, PROTO_FLOOD_SEED, 4, 0, 17};
	uint32_t v = 128;
	const struct {
		uint16_t op;
		const void *p;
		size_t len;
	} fixed[] = {
		{PROTO_SET_STENCIL, &st, sizeof(st)},
		{PROTO_CLEAR_STENCIL, &v, 4},
		{PROTO_SET_MASK, &mk, sizeof(mk)},
		{PROTO_CLEAR_MASK, &v, 4},
		{PROTO_SET_COLOR_WRITE, &(uint32_t){0}, 4},
		{PROTO_ACCUM, &ac, sizeof(ac)},
		{PROTO_FLOOD, &fl, sizeof(fl)},
		{PROTO_STATS, &v, 4},
	};
	struct proto_request req;
	const char *why;
	uint32_t counts[2] = {3, 4};
	double pts[14];
	size_t n;

	for (size_t i = 0; i < sizeof(fixed) / sizeof(fixed[0]); i++) {
		n = proto_encode(buf, sizeof(buf), fixed[i].op, 0, fixed[i].p, fixed[i].len, NULL,
				 0);
		CHECK(n && proto_decode_request(buf, n, &req, &why) == PROTO_ERR_NONE &&
			      req.opcode == fixed[i].op &&
			      memcmp(&req.u, fixed[i].p, fixed[i].len) == 0,
		      "%s does not decode to its payload", proto_opcode_name(fixed[i].op));
	}
	for (int i = 0; i < 14; i++)
		pts[i] = 0.1 * i * i - 3;
	{
		struct proto_motion m = motion_ok;
		uint8_t tail[8 + sizeof(pts)];

		m.ncontours = 2;
		memcpy(tail, counts, 8);
		memcpy(tail + 8, pts, sizeof(pts));
		n = proto_encode(buf, sizeof(buf), PROTO_MOTION, PROTO_F64, &m, sizeof(m), tail,
				 sizeof(tail));
		CHECK(n && proto_decode_request(buf, n, &req, &why) == PROTO_ERR_NONE &&
			      memcmp(&req.u.motion.m, &m, sizeof(m)) == 0 &&
			      req.u.motion.poly.npoints == 7 && req.u.motion.poly.counts[1] == 4,
		      "MOTION does not decode to what was encoded");
		for (int i = 0; n && i < 7; i++) {
			struct proto_point64 p = proto_points_get(req.u.motion.poly.pts, true, i);

			CHECK(p.x == pts[2 * i] && p.y == pts[2 * i + 1], "MOTION point %d", i);
		}
	}
}

int main(void)
{
	RUN(set_stencil_fields_and_refusals);
	RUN(clear_values_are_bytes);
	RUN(set_mask_and_color_write);
	RUN(accum_ops_and_values);
	RUN(motion_decodes_its_poses_and_polygon);
	RUN(motion_refusals);
	RUN(motion_point_not_finite);
	RUN(flood_fields_and_refusals);
	RUN(stats_request_and_event);
	RUN(encode_decode_round_trip);
	return check_done();
}
