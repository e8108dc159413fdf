// SPDX-License-Identifier: MIT
/*
 * librasterd's stencil, mask, colour-write, accumulation, motion, flood
 * and stats calls: each queues one request whose fields, as the fake
 * daemon decodes them with proto, are the call's arguments; a motion's
 * polygon travels in the very bytes rd_polygon_d() gives the same points;
 * what the wire cannot carry is -EINVAL with nothing queued; rd_stats
 * takes its one STATS_DATA, returns a refusal, and breaks on an answer
 * that names another request.
 */
#include <math.h>
#include <stdlib.h>
#include <sys/wait.h>

#include "../check.h"
#include "client_peer.h"

static uint32_t buf[1024];

static bool next(struct peer_fixture *f, uint16_t op)
{
	return fixture_next(f, buf, sizeof(buf), op);
}

/* Every func and op, each in both op slots, with distinct ref, mask and write mask. */
static void test_stencil_fields(void)
{
	struct peer_fixture f;
	int good = 0;

	if (!fixture_start(&f))
		return;
	for (unsigned fn = 0; fn <= RD_STENCIL_ALWAYS; fn++) {
		for (unsigned op = 0; op <= RD_STENCIL_INVERT; op++) {
			uint8_t ref = (uint8_t)(fn * 31 + op), mask = (uint8_t)(0xf0 ^ op);
			uint8_t wm = (uint8_t)(0x0f + fn);
			const struct proto_set_stencil *s = &f.r.u.set_stencil;
			unsigned other = RD_STENCIL_INVERT - op;

			good += rd_set_stencil(f.c, fn & 1, (enum rd_stencil_func)fn, ref, mask,
					       (enum rd_stencil_op)op, (enum rd_stencil_op)other,
					       wm) == 0 &&
				next(&f, PROTO_SET_STENCIL) && s->enable == (fn & 1) &&
				s->func == fn && s->ref == ref && s->mask == mask &&
				s->write_mask == wm && s->op_fail == op && s->op_pass == other &&
				!s->reserved && !s->reserved2;
		}
	}
	CHECK(good == 64, "%d of 64 stencil states as given", good);
	CHECK(rd_clear_stencil(f.c, 0) == 0 && next(&f, PROTO_CLEAR_STENCIL) &&
		      f.r.u.clear_stencil.value == 0,
	      "clear 0");
	CHECK(rd_clear_stencil(f.c, 255) == 0 && next(&f, PROTO_CLEAR_STENCIL) &&
		      f.r.u.clear_stencil.value == 255,
	      "clear 255");
	fixture_stop(&f);
}

static void test_mask_color_write_accum_fields(void)
{
	struct peer_fixture f;
	int good = 0;

	if (!fixture_start(&f))
		return;
	for (unsigned op = 0; op <= RD_MASK_SUBTRACT; op++)
		for (unsigned k = 0; k < 4; k++)
			good += rd_set_mask(f.c, k & 1, k & 2, (enum rd_mask_op)op) == 0 &&
				next(&f, PROTO_SET_MASK) && f.r.u.set_mask.use == (k & 1) &&
				f.r.u.set_mask.write == !!(k & 2) && f.r.u.set_mask.op == op;
	CHECK(good == 16, "%d of 16 mask states as given", good);
	CHECK(rd_clear_mask(f.c, 128) == 0 && next(&f, PROTO_CLEAR_MASK) &&
		      f.r.u.clear_mask.value == 128,
	      "clear mask");
	CHECK(rd_set_color_write(f.c, false) == 0 && next(&f, PROTO_SET_COLOR_WRITE) &&
		      f.r.u.set_color_write.enable == 0,
	      "colour writes off");
	CHECK(rd_set_color_write(f.c, true) == 0 && next(&f, PROTO_SET_COLOR_WRITE) &&
		      f.r.u.set_color_write.enable == 1,
	      "colour writes on");
	good = 0;
	for (unsigned op = 0; op <= RD_ACCUM_RETURN; op++) {
		float v = (op == 2 ? -1.0f : 1.0f) / (float)(1u << (op + 1));

		good += rd_accum(f.c, (enum rd_accum_op)op, v) == 0 && next(&f, PROTO_ACCUM) &&
			f.r.u.accum.op == op && f.r.u.accum.value == v;
	}
	CHECK(good == 5, "%d of 5 accumulation ops as given", good);
	CHECK(rd_free_buffers(f.c, RD_BUFFER_STENCIL | RD_BUFFER_ACCUM) == 0 &&
		      next(&f, PROTO_FREE_BUFFERS) &&
		      f.r.u.free_buffers.buffers == (PROTO_BUFFER_STENCIL | PROTO_BUFFER_ACCUM),
	      "free stencil and accum");
	CHECK(rd_free_buffers(f.c, RD_BUFFER_ALL) == 0 && next(&f, PROTO_FREE_BUFFERS) &&
		      f.r.u.free_buffers.buffers == PROTO_BUFFER_ALL,
	      "free all");
	fixture_stop(&f);
}

static void test_flood_fields(void)
{
	struct peer_fixture f;
	const struct proto_flood *d = &f.r.u.flood;

	if (!fixture_start(&f))
		return;
	CHECK(rd_flood(f.c, -7, 2147483647, RD_FLOOD_BOUNDARY, 8, 0x80ff0000, 255) == 0 &&
		      next(&f, PROTO_FLOOD) && d->x == -7 && d->y == 2147483647 &&
		      d->mode == PROTO_FLOOD_BOUNDARY && d->connectivity == 8 &&
		      d->boundary == 0x80ff0000 && d->tolerance == 255,
	      "boundary fill");
	CHECK(rd_flood(f.c, 10, 20, RD_FLOOD_SEED, 4, 0, 0) == 0 && next(&f, PROTO_FLOOD) &&
		      d->x == 10 && d->y == 20 && d->mode == PROTO_FLOOD_SEED &&
		      d->connectivity == 4 && d->tolerance == 0,
	      "seed fill");
	fixture_stop(&f);
}

static const struct rd_motion spin = {
	.pivot = {50.25, -3},
	.from = {1, 2, 0, 1},
	.to = {-0.1, 1e300, 3.0 / 7, 2.5},
	.samples = 16,
	.time = RD_TIME_JITTER,
	.seed = 0xdeadbeef,
};

static bool pose_is(const struct proto_pose *p, const struct rd_pose *want)
{
	return p->tx == want->tx && p->ty == want->ty && p->angle == want->angle &&
	       p->scale == want->scale;
}

/* The decoded motion is spin's, doubles as given, with the counts and points of pts. */
static bool motion_is(const struct proto_request *r, const struct rd_dpoint *pts,
		      const uint32_t *counts, uint32_t nc)
{
	const struct proto_motion *m = &r->u.motion.m;
	const struct proto_runs *p = &r->u.motion.poly;
	uint32_t n = 0;

	if (m->samples != spin.samples || m->time != PROTO_TIME_JITTER || m->seed != spin.seed ||
	    m->ncontours != nc || m->pivot_x != spin.pivot.x || m->pivot_y != spin.pivot.y ||
	    !pose_is(&m->from, &spin.from) || !pose_is(&m->to, &spin.to) || p->ncontours != nc)
		return false;
	for (uint32_t i = 0; i < nc; i++) {
		if (p->counts[i] != counts[i])
			return false;
		n += counts[i];
	}
	for (uint32_t i = 0; i < n; i++) {
		struct proto_point64 q = proto_points_get(p->pts, proto_request_f64(r), i);

		if (q.x != pts[i].x || q.y != pts[i].y)
			return false;
	}
	return p->npoints == n;
}

/* Flush and read the next request's bytes into b (cap bytes): its size, 0 on failure. */
static size_t next_bytes(struct peer_fixture *f, uint8_t *b, size_t cap)
{
	struct proto_header h;

	if (rd_flush(f->c) < 0 || !read_all(f->peer, &h, sizeof(h)) || h.size > cap)
		return 0;
	memcpy(b, &h, sizeof(h));
	return read_all(f->peer, b + sizeof(h), h.size - sizeof(h)) ? h.size : 0;
}

/*
 * Float-exact points go as float32, one that is not sends them all as
 * float64; either way the polygon after the motion is, byte for byte, what
 * follows POLYGON's contour count for the same points.
 */
static void test_motion_fields_and_encoding(void)
{
	struct rd_dpoint pts[5] = {{0, 0}, {10, 0.5}, {0, 10}, {1, 1}, {-2, 3}};
	const uint32_t counts[2] = {3, 2};
	static uint8_t a[4096], b[4096];
	struct peer_fixture f;
	size_t na, nb;

	if (!fixture_start(&f))
		return;
	CHECK(rd_motion(f.c, pts, counts, 2, &spin) == 0 && next(&f, PROTO_MOTION) &&
		      !proto_request_f64(&f.r) && motion_is(&f.r, pts, counts, 2),
	      "float32 points and the motion as given");
	pts[4].y = 10000030.5;
	CHECK(rd_motion(f.c, pts, counts, 2, &spin) == 0 && next(&f, PROTO_MOTION) &&
		      proto_request_f64(&f.r) && motion_is(&f.r, pts, counts, 2),
	      "float64 when one point is not a float");
	CHECK(rd_motion(f.c, NULL, NULL, 0, &spin) == 0 && next(&f, PROTO_MOTION) &&
		      motion_is(&f.r, pts, counts, 0),
	      "no contours");
	for (int k = 0; k < 2; k++) {
		pts[4].y = k ? 0.1 : 3;
		rd_motion(f.c, pts, counts, 2, &spin);
		na = next_bytes(&f, a, sizeof(a));
		rd_polygon_d(f.c, pts, counts, 2);
		nb = next_bytes(&f, b, sizeof(b));
		CHECK(na && nb && na - sizeof(struct proto_motion) == nb - 4 &&
			      !memcmp(a + 8 + sizeof(struct proto_motion), b + 12, nb - 12) &&
			      (a[3] & 0x80) == (b[3] & 0x80),
		      "%s: the polygon of rd_polygon_d's request (%zu, %zu bytes)",
		      k ? "float64" : "float32", na, nb);
	}
	fixture_stop(&f);
}

/* Read one request from fd: 0 when it is a whole MOTION of float64 points, count of them. */
static int read_motion(int fd, uint32_t count)
{
	uint32_t *m = malloc(PROTO_MAX_MESSAGE);
	struct proto_request r;
	struct proto_header h;
	const char *why;
	bool ok = m && read_all(fd, &h, sizeof(h)) && h.size <= PROTO_MAX_MESSAGE &&
		  h.opcode == PROTO_MOTION && read_all(fd, m + 2, h.size - sizeof(h));

	if (ok) {
		memcpy(m, &h, sizeof(h));
		ok = proto_decode_request(m, h.size, &r, &why) == PROTO_ERR_NONE &&
		     proto_request_f64(&r) && r.u.motion.poly.npoints == count &&
		     proto_points_get(r.u.motion.poly.pts, true, count - 1).x == 0.5 + count;
	}
	free(m);
	return ok ? 0 : 1;
}

/*
 * The most float32 points that fit one message go, one more is -E2BIG;
 * float64 reaches the limit at half as many, and the largest such motion
 * arrives whole.
 */
static void test_motion_limit(void)
{
	size_t room =
		PROTO_MAX_MESSAGE - sizeof(struct proto_header) - sizeof(struct proto_motion) - 4;
	uint32_t count = (uint32_t)(room / 8) + 1;
	struct rd_dpoint *pts = calloc(count, sizeof(*pts));
	struct peer_fixture f;
	int status = -1;
	uint32_t before;
	pid_t pid;

	if (!pts || !fixture_start(&f)) {
		free(pts);
		return;
	}
	before = rd_last_request(f.c);
	CHECK(rd_motion(f.c, pts, &count, 1, &spin) == -E2BIG, "float32: one point over 1 MiB");
	count = (uint32_t)(room / 16) + 1;
	pts[count - 2].x = 0.5 + (count - 1);
	pts[0].y = 0.1;
	CHECK(rd_motion(f.c, pts, &count, 1, &spin) == -E2BIG, "float64: one point over");
	CHECK(rd_last_request(f.c) == before && rd_flush(f.c) == 0 && peer_pending(f.peer) == 0,
	      "nothing queued");
	count--;
	CHECK(rd_motion(f.c, pts, &count, 1, &spin) == 0 && rd_last_request(f.c) == before + 1,
	      "float64 at the limit queued");
	pid = fork();
	if (pid == 0) {
		int ret;

		close(rd_fd(f.c));
		ret = read_motion(f.peer, count);

		free(pts);
		_exit(ret);
	}
	CHECK(pid > 0 && rd_flush(f.c) == 0, "written");
	fixture_stop(&f);
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "the peer read no whole motion");
	free(pts);
}

/* What the wire cannot carry is refused before anything is queued. */
static void test_bad_arguments_queue_nothing(void)
{
	const struct rd_dpoint pts[3] = {{0, 0}, {1, 0}, {0, 1}};
	const uint32_t three = 3;
	struct peer_fixture f;
	uint32_t before;

	if (!fixture_start(&f))
		return;
	before = rd_last_request(f.c);
	CHECK(rd_set_stencil(f.c, true, RD_STENCIL_ALWAYS, 1, 0xff, (enum rd_stencil_op)8,
			     RD_STENCIL_KEEP, 0xff) == -EINVAL,
	      "fail op 8");
	/* 256 would go out as 0, KEEP, through the byte: not a valid op by accident */
	CHECK(rd_set_stencil(f.c, true, RD_STENCIL_ALWAYS, 1, 0xff, RD_STENCIL_KEEP,
			     (enum rd_stencil_op)256, 0xff) == -EINVAL,
	      "pass op 256");
	CHECK(rd_set_stencil(f.c, true, RD_STENCIL_ALWAYS, 1, 0xff, (enum rd_stencil_op) - 1,
			     RD_STENCIL_KEEP, 0xff) == -EINVAL,
	      "op -1");
	CHECK(rd_motion(f.c, pts, &three, 1, NULL) == -EINVAL, "NULL motion");
	CHECK(rd_motion(f.c, NULL, &three, 1, &spin) == -EINVAL, "NULL points");
	CHECK(rd_motion(f.c, pts, NULL, 1, &spin) == -EINVAL, "NULL counts");
	CHECK(rd_stats(f.c, NULL) == -EINVAL, "NULL stats");
	CHECK(rd_last_request(f.c) == before, "no request numbers used");
	CHECK(rd_flush(f.c) == 0 && peer_pending(f.peer) == 0, "nothing written");
	CHECK(rd_set_stencil(f.c, true, (enum rd_stencil_func)9, 0, 0, RD_STENCIL_KEEP,
			     RD_STENCIL_KEEP, 0) == 0 &&
		      rd_accum(f.c, RD_ACCUM_ACCUM, NAN) == 0 &&
		      rd_flood(f.c, 0, 0, RD_FLOOD_SEED, 5, 0, 0) == 0 &&
		      rd_last_request(f.c) == before + 3,
	      "what the wire carries is the daemon's to refuse");
	fixture_stop(&f);
}

static struct proto_stats_data stats_for(uint32_t token)
{
	return (struct proto_stats_data){
		.token = token,
		.width = 640,
		.height = 480,
		.textures = 3,
		.pixels = 2ull * 640 * 480 * 4,
		.depth = 640 * 480 * 4,
		.stencil = 640 * 480,
		.mask = 640 * 480 + 1,
		.accum = 16ull * 640 * 480,
		.texture_bytes = 1ull << 33,
		.total = 0x123456789abcdefull,
		.limit = 1ull << 40,
	};
}

static void test_stats_answer(void)
{
	struct proto_stats_data d;
	struct peer_fixture f;
	struct rd_stats s;

	if (!fixture_start(&f))
		return;
	d = stats_for(rd_last_request(f.c) + 1);
	peer_send(f.peer, PROTO_STATS_DATA, 0, &d, sizeof(d), NULL, 0);
	CHECK(rd_stats(f.c, &s) == 0, "answered");
	CHECK(s.width == d.width && s.height == d.height && s.textures == d.textures &&
		      s.pixels == d.pixels && s.depth == d.depth && s.stencil == d.stencil &&
		      s.mask == d.mask && s.accum == d.accum &&
		      s.texture_bytes == d.texture_bytes && s.total == d.total &&
		      s.limit == d.limit,
	      "every field as sent");
	CHECK(peer_read(f.peer, buf, sizeof(buf), &f.r) == PROTO_ERR_NONE &&
		      f.r.opcode == PROTO_STATS && f.r.u.stats.token == rd_last_request(f.c),
	      "STATS with its request number as token");
	fixture_stop(&f);
}

static void send_sync_done(int peer, uint32_t token)
{
	struct proto_sync_done s = {token};

	peer_send(peer, PROTO_SYNC_DONE, 0, &s, sizeof(s), NULL, 0);
}

/* A daemon without the request refuses it: the errno at once, stats zeroed, not again by rd_sync.
 */
static void test_stats_refused(void)
{
	struct proto_error_event e = {2, PROTO_ERR_BAD_OPCODE, 14};
	struct peer_fixture f;
	struct rd_stats s;

	if (!fixture_start(&f))
		return;
	memset(&s, 0xa5, sizeof(s));
	peer_send(f.peer, PROTO_ERROR, 0, &e, sizeof(e), "unknown opcode", 14);
	CHECK(rd_stats(f.c, &s) == -EOPNOTSUPP, "refusal returned");
	CHECK(s.width == 0 && s.total == 0 && s.limit == 0, "stats zeroed");
	send_sync_done(f.peer, 3);
	CHECK(rd_sync(f.c, NULL) == 0, "and not again by rd_sync");
	fixture_stop(&f);
}

/* An answer for another request, or one nobody asked for, breaks the connection. */
static void test_stats_broken_answers_are_fatal(void)
{
	struct proto_stats_data d = stats_for(7);
	struct peer_fixture f;
	struct rd_stats s;

	if (!fixture_start(&f))
		return;
	peer_send(f.peer, PROTO_STATS_DATA, 0, &d, sizeof(d), NULL, 0);
	CHECK(rd_stats(f.c, &s) == -EPROTO && s.total == 0, "another token");
	CHECK(rd_clear_stencil(f.c, 0) == -EPROTO, "sticky");
	fixture_stop(&f);
	if (!fixture_start(&f))
		return;
	d = stats_for(2);
	peer_send(f.peer, PROTO_STATS_DATA, 0, &d, sizeof(d), NULL, 0);
	CHECK(rd_dispatch(f.c) == -EPROTO, "unasked for");
	fixture_stop(&f);
}

int main(void)
{
	RUN(test_stencil_fields);
	RUN(test_mask_color_write_accum_fields);
	RUN(test_flood_fields);
	RUN(test_motion_fields_and_encoding);
	RUN(test_motion_limit);
	RUN(test_bad_arguments_queue_nothing);
	RUN(test_stats_answer);
	RUN(test_stats_refused);
	RUN(test_stats_broken_answers_are_fatal);
	return check_done();
}
