// SPDX-License-Identifier: MIT
/*
 * librasterd drawing calls: each queues exactly one request carrying its
 * arguments, as the fake daemon decodes it with proto; one polygon is also
 * compared with bytes built by hand from the protocol description. The
 * double calls send their float twin's bytes when float32 holds the values,
 * float64 when it does not.
 */
#include <math.h>
#include <stdlib.h>
#include <sys/wait.h>

#include "../check.h"
#include "client_peer.h"

static uint32_t req_buf[256];

/* Flush and decode the next request; false unless it is valid and op. */
static bool next(struct peer_fixture *f, uint16_t op)
{
	return fixture_next(f, req_buf, sizeof(req_buf), op);
}

static void test_state_calls(void)
{
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	CHECK(rd_set_color(f.c, 0x80112233) == 0 && next(&f, PROTO_SET_COLOR) &&
	      f.r.u.set_color.argb == 0x80112233, "color");
	CHECK(rd_set_aa(f.c, RD_AA_JITTER, 99) == 0 && next(&f, PROTO_SET_AA) &&
	      f.r.u.set_aa.mode == PROTO_AA_JITTER && f.r.u.set_aa.seed == 99, "aa");
	CHECK(rd_set_stroke(f.c, 3.5f, RD_CAP_ROUND, RD_JOIN_BEVEL, 2) == 0 &&
	      next(&f, PROTO_SET_STROKE) && f.r.u.set_stroke.width == 3.5f &&
	      f.r.u.set_stroke.cap == PROTO_CAP_ROUND && f.r.u.set_stroke.join == PROTO_JOIN_BEVEL &&
	      f.r.u.set_stroke.miter_limit == 2, "stroke");
	CHECK(rd_set_fill_rule(f.c, RD_FILL_EVEN_ODD) == 0 && next(&f, PROTO_SET_FILL_RULE) &&
	      f.r.u.set_fill_rule.rule == PROTO_FILL_EVEN_ODD, "fill rule");
	CHECK(rd_set_clip(f.c, -3, 4, 50, 60) == 0 && next(&f, PROTO_SET_CLIP) && f.r.flags == 0 &&
	      f.r.u.set_clip.x == -3 && f.r.u.set_clip.y == 4 && f.r.u.set_clip.w == 50 &&
	      f.r.u.set_clip.h == 60, "clip");
	CHECK(rd_reset_clip(f.c) == 0 && next(&f, PROTO_SET_CLIP) &&
	      f.r.flags == PROTO_CLIP_RESET, "reset clip");
	CHECK(rd_layer(f.c, 5, -6, 100, 80, -2, false) == 0 && next(&f, PROTO_SET_LAYER) &&
	      f.r.u.set_layer.x == 5 && f.r.u.set_layer.y == -6 && f.r.u.set_layer.w == 100 &&
	      f.r.u.set_layer.h == 80 && f.r.u.set_layer.z == -2 && f.r.u.set_layer.visible == 0,
	      "layer");
	CHECK(rd_last_request(f.c) == 8, "7 requests after HELLO: %u", rd_last_request(f.c));
	fixture_stop(&f);
}

static void test_drawing_calls(void)
{
	struct rd_point pts[4] = { { 0, 0 }, { 10, 0 }, { 10, 10 }, { -1e20f, 0.25f } };
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	CHECK(rd_clear(f.c, 0xff00ff00) == 0 && next(&f, PROTO_CLEAR) &&
	      f.r.u.clear.argb == 0xff00ff00, "clear");
	CHECK(rd_line(f.c, 1, 2, 3, 4) == 0 && next(&f, PROTO_LINE) && f.r.u.line.a.x == 1 &&
	      f.r.u.line.a.y == 2 && f.r.u.line.b.x == 3 && f.r.u.line.b.y == 4, "line");
	CHECK(rd_rect(f.c, 0.5f, 1.5f, 20, 0) == 0 && next(&f, PROTO_RECT) &&
	      f.r.u.rect.x == 0.5f && f.r.u.rect.y == 1.5f && f.r.u.rect.w == 20 &&
	      f.r.u.rect.h == 0, "rect");
	CHECK(rd_polyline(f.c, pts, 4, true) == 0 && next(&f, PROTO_POLYLINE) &&
	      f.r.flags == PROTO_POLYLINE_CLOSED && f.r.u.polyline.count == 4 &&
	      !memcmp(f.r.u.polyline.pts, pts, sizeof(pts)), "closed polyline");
	CHECK(rd_polyline(f.c, pts, 2, false) == 0 && next(&f, PROTO_POLYLINE) &&
	      f.r.flags == 0 && f.r.u.polyline.count == 2, "open polyline");
	CHECK(rd_polyline(f.c, NULL, 0, false) == 0 && next(&f, PROTO_POLYLINE) &&
	      f.r.u.polyline.count == 0, "empty polyline");
	fixture_stop(&f);
}

static void test_polygon_wire_bytes(void)
{
	struct rd_point pts[4] = { { 1, 2 }, { 3, 4 }, { 5, 6 }, { 0.5f, -2 } };
	uint32_t counts[2] = { 3, 1 };
	/* POLYGON (10), size 8 + 4 + 2 * 4 + 4 * 8 = 52, then ncontours, counts, points */
	static const uint32_t want[13] = {
		10 | 0 << 16, 52, 2, 3, 1,
		0x3f800000, 0x40000000, 0x40400000, 0x40800000,
		0x40a00000, 0x40c00000, 0x3f000000, 0xc0000000,
	};
	uint32_t got[13] = { 0 };
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	CHECK(rd_polygon(f.c, pts, counts, 2) == 0 && rd_flush(f.c) == 0, "queued");
	CHECK(peer_pending(f.peer) == 52, "%d bytes", peer_pending(f.peer));
	CHECK(read_all(f.peer, got, sizeof(got)) && !memcmp(got, want, sizeof(want)),
	      "bytes as the protocol describes them");
	CHECK(rd_polygon(f.c, NULL, NULL, 0) == 0 && next(&f, PROTO_POLYGON) &&
	      f.r.u.polygon.ncontours == 0, "empty polygon");
	fixture_stop(&f);
}

static void test_present_numbers_frames_and_flushes(void)
{
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	rd_line(f.c, 0, 0, 1, 1);
	CHECK(rd_present(f.c) == 1, "first present is frame 1");
	CHECK(peer_pending(f.peer) == 24 + 8, "present flushed line and itself: %d",
	      peer_pending(f.peer));
	CHECK(rd_present(f.c) == 2 && rd_present(f.c) == 3, "frames 2, 3");
	CHECK(next(&f, PROTO_LINE) && next(&f, PROTO_PRESENT), "line then present");
	fixture_stop(&f);
}

static void test_bad_arguments_queue_nothing(void)
{
	struct rd_point *big = calloc(PROTO_MAX_MESSAGE / 8, sizeof(*big));
	uint32_t counts[2] = { 2, PROTO_MAX_MESSAGE / 8 - 2 };
	struct peer_fixture f;
	uint32_t before;

	if (!big || !fixture_start(&f))
		return;
	before = rd_last_request(f.c);
	CHECK(rd_polyline(f.c, NULL, 3, false) == -EINVAL, "NULL points");
	CHECK(rd_polygon(f.c, NULL, counts, 2) == -EINVAL, "NULL points in a polygon");
	CHECK(rd_polygon(f.c, big, NULL, 2) == -EINVAL, "NULL counts");
	CHECK(rd_polyline(f.c, big, PROTO_MAX_MESSAGE / 8, false) == -E2BIG, "over 1 MiB");
	CHECK(rd_polygon(f.c, big, counts, 2) == -E2BIG, "polygon over 1 MiB");
	CHECK(rd_last_request(f.c) == before, "no request numbers used");
	CHECK(rd_flush(f.c) == 0 && peer_pending(f.peer) == 0, "nothing written");
	CHECK(rd_line(f.c, NAN, 0, 1, 1) == 0, "values are the daemon's to check");
	free(big);
	fixture_stop(&f);
}

/* Read one request of exactly the message limit from fd: 0 when it is a whole POLYGON. */
static int read_largest(int fd)
{
	uint8_t *buf = malloc(PROTO_MAX_MESSAGE);
	struct proto_header h;
	bool whole = buf && read_all(fd, &h, sizeof(h)) && h.size == PROTO_MAX_MESSAGE &&
		     h.opcode == PROTO_POLYGON && read_all(fd, buf, h.size - sizeof(h));

	free(buf);
	return whole ? 0 : 1;
}

/*
 * One contour of 131,070 points makes a POLYGON of exactly 1 MiB, header,
 * count and contour size included: it is sent whole; one point more is
 * refused without using a request number.
 */
static void test_message_of_the_limit_is_sent_and_one_more_point_refused(void)
{
	uint32_t count = (PROTO_MAX_MESSAGE - sizeof(struct proto_header) - 8) / 8;
	struct rd_point *pts = calloc(count + 1, sizeof(*pts));
	struct peer_fixture f;
	int status = -1;
	uint32_t before;
	pid_t pid;

	if (!pts || !fixture_start(&f))
		return;
	before = rd_last_request(f.c);
	CHECK(rd_polygon(f.c, pts, &count, 1) == 0, "1 MiB polygon queued");
	CHECK(rd_last_request(f.c) == before + 1, "one request");
	count++;
	CHECK(rd_polygon(f.c, pts, &count, 1) == -E2BIG, "one point more is over the limit");
	CHECK(rd_last_request(f.c) == before + 1, "no request number used");
	pid = fork();
	if (pid == 0) {
		close(rd_fd(f.c));
		_exit(read_largest(f.peer));
	}
	CHECK(pid > 0 && rd_flush(f.c) == 0, "written");
	/* the reader sees the end of the stream if it waits for more than was written */
	fixture_stop(&f);
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0,
	      "the peer read no whole 1 MiB polygon");
	free(pts);
}

/* Flush and read the next request's bytes into buf (256 words): its size, 0 on failure. */
static size_t next_bytes(struct peer_fixture *f, uint32_t *buf)
{
	struct proto_header h;

	if (rd_flush(f->c) < 0 || !read_all(f->peer, &h, sizeof(h)) || h.size > 1024)
		return 0;
	memcpy(buf, &h, sizeof(h));
	return read_all(f->peer, buf + 2, h.size - sizeof(h)) ? h.size : 0;
}

/*
 * Each double call given values that are floats exactly sends the very
 * bytes of its float twin (float32, no flag).
 */
static void test_double_calls_send_float32_when_it_holds_the_values(void)
{
	static const struct rd_point fp[4] = {{0.5f, -3}, {1e30f, 7.25f}, {-1e-30f, 0}, {5, 6}};
	static const struct rd_dpoint dp[4] = {
		{0.5, -3}, {(double)1e30f, 7.25}, {(double)-1e-30f, 0}, {5, 6}};
	static const uint32_t counts[2] = {3, 1};
	uint32_t a[256], b[256];
	struct peer_fixture f;
	int same = 0;
	size_t n;

	if (!fixture_start(&f))
		return;
	rd_line(f.c, 1, 2.5f, -3, 1e30f);
	n = next_bytes(&f, a);
	rd_line_d(f.c, 1, 2.5, -3, (double)1e30f);
	same += n == 24 && next_bytes(&f, b) == n && !memcmp(a, b, n);
	rd_rect(f.c, 0.25f, 1, 2, 3);
	n = next_bytes(&f, a);
	rd_rect_d(f.c, 0.25, 1, 2, 3);
	same += n == 24 && next_bytes(&f, b) == n && !memcmp(a, b, n);
	rd_polyline(f.c, fp, 4, true);
	n = next_bytes(&f, a);
	rd_polyline_d(f.c, dp, 4, true);
	same += n && next_bytes(&f, b) == n && !memcmp(a, b, n);
	rd_segments(f.c, fp, 2);
	n = next_bytes(&f, a);
	rd_segments_d(f.c, dp, 2);
	same += n && next_bytes(&f, b) == n && !memcmp(a, b, n);
	rd_polygon(f.c, fp, counts, 2);
	n = next_bytes(&f, a);
	rd_polygon_d(f.c, dp, counts, 2);
	same += n && next_bytes(&f, b) == n && !memcmp(a, b, n);
	rd_polygons(f.c, fp, counts, 2);
	n = next_bytes(&f, a);
	rd_polygons_d(f.c, dp, counts, 2);
	same += n && next_bytes(&f, b) == n && !memcmp(a, b, n);
	CHECK(same == 6, "%d of 6 double calls sent their float call's bytes", same);
	fixture_stop(&f);
}

/* Whether the decoded request has PROTO_F64 and its n points are want's. */
static bool carries(const struct proto_request *r, const struct proto_points *pts,
		    const struct rd_dpoint *want, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		struct proto_point64 p = proto_points_get(pts, proto_request_f64(r), i);

		if (p.x != want[i].x || p.y != want[i].y)
			return false;
	}
	return proto_request_f64(r);
}

/*
 * One value that is not a float (past 2^24 with a half, 1e15 with a
 * fraction, past float's range) makes a request float64, whole; NaN and
 * Inf go as float32, for the daemon to refuse.
 */
static void test_double_calls_send_float64_when_float32_loses_a_value(void)
{
	static const struct rd_dpoint p[4] = {
		{1, 2}, {3, 10000030.5}, {1e15 + 0.25, -4}, {1e39, 0}};
	static const uint32_t counts[2] = {1, 3};
	const struct rd_dpoint line[2] = {{10000030.5, 0}, {1, 2}}, rect[2] = {{0, 0.1}, {1, 1}};
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	CHECK(rd_line_d(f.c, 10000030.5, 0, 1, 2) == 0 && next(&f, PROTO_LINE) &&
		      f.r.flags == PROTO_F64 && f.r.u.line.a.x == line[0].x && f.r.u.line.b.y == 2,
	      "line");
	CHECK(rd_rect_d(f.c, rect[0].x, rect[0].y, 1, 1) == 0 && next(&f, PROTO_RECT) &&
		      f.r.flags == PROTO_F64 && f.r.u.rect.y == 0.1 && f.r.u.rect.w == 1,
	      "rect");
	CHECK(rd_polyline_d(f.c, p, 4, true) == 0 && next(&f, PROTO_POLYLINE) &&
		      f.r.flags == (PROTO_F64 | PROTO_POLYLINE_CLOSED) &&
		      carries(&f.r, f.r.u.polyline.pts, p, 4),
	      "polyline");
	CHECK(rd_segments_d(f.c, p, 2) == 0 && next(&f, PROTO_SEGMENTS) &&
		      f.r.u.segments.count == 2 && carries(&f.r, f.r.u.segments.pts, p, 4),
	      "segments");
	CHECK(rd_polygon_d(f.c, p, counts, 2) == 0 && next(&f, PROTO_POLYGON) &&
		      f.r.u.polygon.npoints == 4 && carries(&f.r, f.r.u.polygon.pts, p, 4),
	      "polygon");
	CHECK(rd_polygons_d(f.c, p + 2, counts, 1) == 0 && next(&f, PROTO_POLYGONS) &&
		      f.r.u.polygon.npoints == 1 && carries(&f.r, f.r.u.polygon.pts, p + 2, 1),
	      "polygons");
	CHECK(rd_line_d(f.c, NAN, 0, 1, INFINITY) == 0 && rd_flush(f.c) == 0 &&
		      peer_pending(f.peer) == 8 + 16,
	      "NaN and Inf are sent, as float32");
	fixture_stop(&f);
}

/* Float64 takes twice the bytes: a polyline of 65536 such points is over 1 MiB. */
static void test_double_calls_refuse_what_float64_makes_too_big(void)
{
	struct rd_dpoint *big = calloc(PROTO_MAX_POINTS, sizeof(*big));
	uint32_t count = PROTO_MAX_POINTS;
	struct peer_fixture f;
	uint32_t before;

	if (!big || !fixture_start(&f))
		return;
	big[7].x = 0.1;
	before = rd_last_request(f.c);
	CHECK(rd_polyline_d(f.c, big, PROTO_MAX_POINTS, false) == -E2BIG, "polyline");
	CHECK(rd_polygon_d(f.c, big, &count, 1) == -E2BIG, "polygon");
	CHECK(rd_segments_d(f.c, big, PROTO_MAX_POINTS / 2) == -E2BIG, "segments");
	CHECK(rd_polyline_d(f.c, NULL, 1, false) == -EINVAL, "NULL points");
	CHECK(rd_last_request(f.c) == before && rd_flush(f.c) == 0 && peer_pending(f.peer) == 0,
	      "nothing queued");
	free(big);
	fixture_stop(&f);
}

/* The int16 calls: the points as they are, flagged PROTO_I16, only to a daemon with the cap. */
static void test_int16_calls(void)
{
	static const struct rd_point16 p[4] = {{-32768, 32767}, {0, -1}, {1919, 1079}, {7, 7}};
	static const uint32_t counts[2] = {3, 1};
	struct proto_welcome w = peer_welcome();
	struct rd_point16 *big = calloc(PROTO_MAX_POINTS + 2, sizeof(*big));
	uint32_t count = 1, before;
	struct peer_fixture f;

	if (!big || !fixture_start(&f)) {
		free(big);
		return;
	}
	before = rd_last_request(f.c);
	CHECK(rd_segments16(f.c, p, 2) == -EOPNOTSUPP && rd_polygon16(f.c, p, counts, 2) ==
		      -EOPNOTSUPP && rd_last_request(f.c) == before,
	      "a daemon without RD_CAPS_I16 is sent nothing");
	fixture_stop(&f);
	w.caps |= PROTO_CAPS_I16;
	if (!fixture_start_with(&f, &w)) {
		free(big);
		return;
	}
	CHECK(rd_segments16(f.c, p, 2) == 0 && next(&f, PROTO_SEGMENTS) &&
		      f.r.flags == PROTO_I16 && f.r.u.segments.count == 2 &&
		      !memcmp(f.r.u.segments.pts, p, sizeof(p)),
	      "segments");
	CHECK(rd_polyline16(f.c, p, 4, true) == 0 && next(&f, PROTO_POLYLINE) &&
		      f.r.flags == (PROTO_I16 | PROTO_POLYLINE_CLOSED) && f.r.u.polyline.count == 4 &&
		      !memcmp(f.r.u.polyline.pts, p, sizeof(p)),
	      "polyline");
	CHECK(rd_polygon16(f.c, p, counts, 2) == 0 && next(&f, PROTO_POLYGON) &&
		      f.r.flags == PROTO_I16 && f.r.u.polygon.ncontours == 2 &&
		      f.r.u.polygon.npoints == 4 && !memcmp(f.r.u.polygon.pts, p, sizeof(p)),
	      "polygon");
	CHECK(rd_polygons16(f.c, p, counts, 2) == 0 && next(&f, PROTO_POLYGONS) &&
		      f.r.u.polygon.ncontours == 2 && !memcmp(f.r.u.polygon.counts, counts, 8) &&
		      !memcmp(f.r.u.polygon.pts, p, sizeof(p)),
	      "polygons");
	before = rd_last_request(f.c);
	CHECK(rd_segments16(f.c, NULL, 1) == -EINVAL, "NULL ends");
	CHECK(rd_polygon16(f.c, p, NULL, 2) == -EINVAL, "NULL counts");
	CHECK(rd_polygons16(f.c, NULL, counts, 2) == -EINVAL, "NULL points");
	CHECK(rd_segments16(f.c, big, UINT32_MAX) == -E2BIG, "2^32 - 1 segments");
	CHECK(rd_last_request(f.c) == before, "a refused call queued something");
	CHECK(rd_polygons16(f.c, big, &count, PROTO_MAX_MESSAGE / 4 + 1) == -E2BIG,
	      "more counts than a message holds");
	free(big);
	fixture_stop(&f);
}

int main(void)
{
	RUN(test_state_calls);
	RUN(test_drawing_calls);
	RUN(test_polygon_wire_bytes);
	RUN(test_present_numbers_frames_and_flushes);
	RUN(test_message_of_the_limit_is_sent_and_one_more_point_refused);
	RUN(test_bad_arguments_queue_nothing);
	RUN(test_double_calls_send_float32_when_it_holds_the_values);
	RUN(test_double_calls_send_float64_when_float32_loses_a_value);
	RUN(test_double_calls_refuse_what_float64_makes_too_big);
	RUN(test_int16_calls);
	return check_done();
}
