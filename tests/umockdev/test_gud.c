/* SPDX-License-Identifier: MIT */
/*
 * The gud backend (daemon/backends/gud.c, with the daemon's own objects)
 * against a fake GUD display that the stock libusb sees through umockdev
 * (fake_gud.h): frames drawn by the rasterizer are presented, and the
 * fake's framebuffer, decoded from what went over the wire, must equal the
 * frame converted to the device's format (gud_convert_rect, itself held to
 * references in tests/unit/test_gud_flush.c) after whole and partial
 * presents, in every GUD format, LZ4 on and off; an error status, a stall
 * and a short write are sent again once, a second error is reported and
 * followed by a whole frame; BUSY is asked again; FULL_UPDATE gets whole
 * frames; a timed-out transfer is sent once more; a display unplugged in
 * the middle of a flush (a transfer failing, or the device removed while
 * one waits) leaves presents reported at once, and plugged in again at
 * another address gets the whole latest frame; blank and brightness reach
 * the device; a bound kernel driver is detached; modes and ids the device
 * lacks are refused.
 *
 * Runs under umockdev's preload library (LD_PRELOAD, see tests/tests.mk).
 */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../check.h"
#include "backend.h"
#include "backends/backends.h"
#include "backends/gud_flush.h"
#include "clock.h"
#include "damage.h"
#include "fake_gud.h"
#include "log.h"
#include "raster.h"

#define W 160
#define H 120

static const struct backend_impl *gud = &backend_gud;

struct seen {
	unsigned presented;
	uint64_t last_frame;
};

static void on_presented(void *data, uint64_t frame, uint64_t time_ns)
{
	struct seen *s = data;

	(void)time_ns;
	s->presented++;
	s->last_frame = frame;
}

static struct fake_gud_model model(void)
{
	struct fake_gud_model m = {
		.vid = GUD_VID_LINUX_GADGET,
		.pid = GUD_PID_LINUX_GADGET,
		.formats = {GUD_FORMAT_XRGB8888, GUD_FORMAT_RGB565, GUD_FORMAT_RGB888,
			    GUD_FORMAT_R8, GUD_FORMAT_R1, GUD_FORMAT_RGB332, GUD_FORMAT_XRGB1111,
			    GUD_FORMAT_ARGB8888},
		.nformats = 8,
		.modes = {{.clock = 1000, .hdisplay = 320, .vdisplay = 240},
			  {.clock = 1000,
			   .hdisplay = W,
			   .vdisplay = H,
			   .flags = GUD_MODE_FLAG_PREFERRED}},
		.nmodes = 2,
		.compression = GUD_COMPRESSION_LZ4,
		.max_buffer_size = 16384,
	};

	return m;
}

/* A scene by the rasterizer: a background, a star, a stroke, a translucent square; step moves it.
 */
static void draw_scene(struct raster_ctx *ctx, struct raster_surface *s, int step)
{
	struct raster_style st = raster_style_default();
	struct raster_point star[10];
	uint32_t count = 10;

	raster_clear(s, NULL, 0xff203050u + (uint32_t)step * 0x00100800u);
	for (int i = 0; i < 10; i++) {
		double r = i % 2 ? 18 : 50, a = i * 3.14159265 / 5 + step * 0.3;

		star[i] = (struct raster_point){80 + r * cos(a), 60 + r * sin(a)};
	}
	st.color = 0xffe08020u;
	raster_fill_polygon(ctx, s, star, &count, 1, &st);
	st.color = 0xff30d0f0u;
	st.line_width = 5;
	raster_stroke_polyline(ctx, s, star, 10, true, &st);
	st.color = 0x80ffffffu;
	raster_fill_rect(ctx, s, 10 + step * 7, 8, 40, 30, &st);
}

struct rig {
	UMockdevTestbed *tb;
	struct fake_gud *fake;
	struct backend *b;
	struct seen seen;
	struct raster_ctx *ctx;
	uint32_t pixels[W * H];
	uint32_t shown[W * H]; /* what the display must show: the damage of every present */
	struct raster_surface s;
};

static unsigned next_addr = 2;

static bool rig_open(struct rig *r, const struct fake_gud_model *m, const char *args)
{
	struct backend_listener l = {on_presented, &r->seen};

	memset(r, 0, sizeof(*r));
	r->tb = umockdev_testbed_new();
	r->fake = fake_gud_new(r->tb, m, next_addr++);
	r->ctx = raster_ctx_create();
	r->s = (struct raster_surface){r->pixels, W, H, W, {0, 0, W, H}, NULL};
	r->b = r->fake ? gud->create(args, &l) : NULL;
	CHECK(r->fake && r->b, "fake %p, backend %p", (void *)r->fake, (void *)r->b);
	return r->b != NULL;
}

static void rig_close(struct rig *r)
{
	gud->destroy(r->b);
	fake_gud_free(r->fake);
	raster_ctx_destroy(r->ctx);
	g_object_unref(r->tb);
}

/* Run the backend's events until n frames were reported or ms passed. */
static bool pump(struct rig *r, unsigned n, int ms)
{
	uint64_t end = clock_now_ns() + (uint64_t)ms * 1000000u;

	while (r->seen.presented < n && clock_now_ns() < end) {
		struct pollfd p = {gud->fd(r->b), POLLIN, 0};

		/* As the daemon does: dispatch only when the backend's fd says so. */
		if (poll(&p, 1, 5) > 0)
			gud->dispatch(r->b);
	}
	return r->seen.presented >= n;
}

/* Run the backend's events for ms. */
static void idle(struct rig *r, int ms)
{
	pump(r, ~0u, ms);
}

static int present(struct rig *r, const struct damage *d)
{
	int ret = gud->present(r->b, r->pixels, W, d);

	for (size_t k = 0; ret == 0 && k < d->n; k++) {
		for (int y = d->r[k].y0; y < d->r[k].y1; y++)
			memcpy(&r->shown[y * W + d->r[k].x0], &r->pixels[y * W + d->r[k].x0],
			       (size_t)(d->r[k].x1 - d->r[k].x0) * 4);
	}
	return ret;
}

static int present_all(struct rig *r)
{
	struct damage d;

	damage_clear(&d);
	damage_add(&d, (struct raster_rect){0, 0, W, H});
	return present(r, &d);
}

/* Bytes of the fake's framebuffer that differ from what it must show, in format (-1: wrong size).
 */
static long differences(struct rig *r, uint8_t format)
{
	size_t size, want = gud_format_pitch(format, W) * H;
	uint8_t *fb = fake_gud_framebuffer(r->fake, &size), *ref = malloc(want);
	long bad = 0;

	gud_convert_rect(format, ref, r->shown, W, (struct raster_rect){0, 0, W, H});
	if (size != want)
		bad = -1;
	for (size_t i = 0; bad >= 0 && i < want; i++)
		bad += fb[i] != ref[i];
	free(fb);
	free(ref);
	return bad;
}

static void every_format_shows_whole_and_partial_frames(void)
{
	static const char *names[] = {"xrgb8888", "argb8888", "rgb888",	  "rgb565",
				      "rgb332",	  "r8",	      "xrgb1111", "r1"};

	/* k 0 with LZ4, 1 without: compressed, the bounding rectangle may cost less than two. */
	for (size_t k = 0; k < 2 * sizeof(names) / sizeof(names[0]); k++) {
		size_t i = k / 2;
		bool lz4 = k % 2 == 0;
		struct fake_gud_model m = model();
		struct fake_gud_stats st;
		struct damage d;
		struct rig r;
		char args[64];
		uint8_t format = gud_format_parse(names[i]);

		snprintf(args, sizeof(args), ",format=%s%s", names[i], lz4 ? "" : ",nolz4");
		if (!rig_open(&r, &m, args))
			return;
		draw_scene(r.ctx, &r.s, 0);
		CHECK(present_all(&r) == 0 && pump(&r, 1, 2000), "%s: first frame", names[i]);
		CHECK(differences(&r, format) == 0, "%s: whole frame: %ld bytes differ", names[i],
		      differences(&r, format));
		/* Two far rectangles of a new picture. */
		draw_scene(r.ctx, &r.s, 1);
		damage_clear(&d);
		damage_add(&d, (struct raster_rect){3, 5, 37, 29});
		damage_add(&d, (struct raster_rect){121, 90, 157, 117});
		fake_gud_stats(r.fake, &st);
		unsigned before = st.set_buffers;

		CHECK(present(&r, &d) == 0 && pump(&r, 2, 2000), "%s: second frame", names[i]);
		fake_gud_stats(r.fake, &st);
		/*
		 * Uncompressed, apart unless their bounding box costs less
		 * (gud_flush.h's model: pixel bytes, GUD_FLUSH_RECT_COST a band,
		 * bands of whole rows within the buffer; x down to the block).
		 */
		uint32_t b = gud_format_block(format), x0 = 3 - 3 % b, x1 = 121 - 121 % b;
		size_t pa = gud_format_pitch(format, 37 - x0), pb = gud_format_pitch(format, 157 - x1),
		       pw = gud_format_pitch(format, 157 - x0), rows = m.max_buffer_size / pw;
		uint64_t apart = 2 * GUD_FLUSH_RECT_COST + pa * 24 + pb * 27,
			 whole = (112 + rows - 1) / rows * GUD_FLUSH_RECT_COST + pw * 112;

		CHECK(lz4 || st.set_buffers - before == (apart <= whole ? 2u : 1u),
		      "%s: %u rectangles for two far ones", names[i], st.set_buffers - before);
		/*
		 * Only the damage changed: elsewhere the fake still shows frame 0,
		 * also where a sub-byte format's rectangle starts left of it (the
		 * backend sends those pixels from its copy of what it sent before).
		 */
		CHECK(differences(&r, format) == 0, "%s: partial frame: %ld bytes differ", names[i],
		      differences(&r, format));
		CHECK(st.format == format && st.width == W && st.display_on && st.controller_on,
		      "%s: state %x %ux%u", names[i], st.format, st.width, st.height);
		rig_close(&r);
	}
}

static void lz4_when_offered_and_wanted(void)
{
	const char *args[] = {NULL, ",nolz4", NULL};

	for (int i = 0; i < 3; i++) {
		struct fake_gud_model m = model();
		struct fake_gud_stats st;
		struct rig r;

		if (i == 2)
			m.compression = 0;
		if (!rig_open(&r, &m, args[i]))
			return;
		draw_scene(r.ctx, &r.s, 2);
		CHECK(present_all(&r) == 0 && pump(&r, 1, 2000), "case %d: frame", i);
		fake_gud_stats(r.fake, &st);
		CHECK(differences(&r, GUD_FORMAT_RGB888) == 0, "case %d: %ld bytes differ", i,
		      differences(&r, GUD_FORMAT_RGB888));
		CHECK(i == 0 ? st.lz4_bands == st.set_buffers && st.bulk_bytes < W * H * 3 / 4
			     : st.lz4_bands == 0 && st.bulk_bytes == W * H * 3,
		      "case %d: %u of %u bands LZ4, %llu bytes", i, st.lz4_bands, st.set_buffers,
		      (unsigned long long)st.bulk_bytes);
		rig_close(&r);
	}
}

static void status_errors_are_retried_once_then_reported(void)
{
	struct fake_gud_model m = model();
	struct fake_gud_stats st;
	struct damage d;
	struct rig r;

	m.flags = GUD_DISPLAY_FLAG_STATUS_ON_SET;
	m.max_buffer_size = 0;
	if (!rig_open(&r, &m, ",nolz4"))
		return;
	draw_scene(r.ctx, &r.s, 0);
	fake_gud_arm(r.fake, FAKE_STATUS_ERROR, 1);
	CHECK(present_all(&r) == 0 && pump(&r, 1, 2000), "frame after one error");
	fake_gud_stats(r.fake, &st);
	/* One band (no buffer limit): its SET_BUFFER twice, its bytes once. */
	CHECK(differences(&r, GUD_FORMAT_RGB888) == 0 && st.set_buffers == 2 &&
		      st.bulk_bytes == W * H * 3,
	      "sent again: %u SET_BUFFERs, %llu bytes", st.set_buffers,
	      (unsigned long long)st.bulk_bytes);
	CHECK(st.status_requests >= 2, "%u GET_STATUS", st.status_requests);

	/* Twice: reported all the same, nothing drawn; the next present sends the whole frame. */
	draw_scene(r.ctx, &r.s, 1);
	fake_gud_arm(r.fake, FAKE_STATUS_ERROR, 2);
	CHECK(present_all(&r) == 0 && pump(&r, 2, 2000), "frame after two errors reported");
	CHECK(differences(&r, GUD_FORMAT_RGB888) > 0, "the failed frame is not on the fake");
	damage_clear(&d);
	damage_add(&d, (struct raster_rect){0, 0, 4, 4});
	CHECK(present(&r, &d) == 0 && pump(&r, 3, 2000), "next frame");
	CHECK(differences(&r, GUD_FORMAT_RGB888) == 0, "whole frame after the failure: %ld",
	      differences(&r, GUD_FORMAT_RGB888));
	rig_close(&r);
}

static void busy_is_asked_again_and_full_update_sends_whole_frames(void)
{
	struct fake_gud_model m = model();
	struct fake_gud_stats st;
	struct damage d;
	struct rig r;

	m.flags = GUD_DISPLAY_FLAG_STATUS_ON_SET | GUD_DISPLAY_FLAG_FULL_UPDATE;
	if (!rig_open(&r, &m, ",nolz4"))
		return;
	draw_scene(r.ctx, &r.s, 0);
	CHECK(present_all(&r) == 0 && pump(&r, 1, 2000), "first frame");
	fake_gud_stats(r.fake, &st);
	unsigned asked = st.status_requests, sets = st.set_buffers;
	uint64_t bytes = st.bulk_bytes;

	draw_scene(r.ctx, &r.s, 1);
	fake_gud_arm(r.fake, FAKE_STATUS_BUSY, 3);
	damage_clear(&d);
	damage_add(&d, (struct raster_rect){10, 10, 20, 20});
	CHECK(present(&r, &d) == 0 && pump(&r, 2, 2000), "second frame");
	fake_gud_stats(r.fake, &st);
	/* The whole frame (4 bands of 16384 bytes), one GET_STATUS a band, 3 more for BUSY. */
	CHECK(st.bulk_bytes - bytes == W * H * 3 && st.set_buffers - sets == 4 &&
		      st.status_requests - asked == 4 + 3,
	      "%llu bytes, %u SET_BUFFERs, %u GET_STATUS",
	      (unsigned long long)(st.bulk_bytes - bytes), st.set_buffers - sets,
	      st.status_requests - asked);
	/* Sent whole, from the backend's copy: outside the damage, what was there. */
	CHECK(differences(&r, GUD_FORMAT_RGB888) == 0, "%ld bytes differ",
	      differences(&r, GUD_FORMAT_RGB888));
	rig_close(&r);
}

static void stalls_and_short_writes_are_sent_again(void)
{
	for (int fault = FAKE_STALL_BULK; fault <= FAKE_SHORT_WRITE; fault++) {
		struct fake_gud_model m = model();
		struct fake_gud_stats st;
		struct rig r;

		if (!rig_open(&r, &m, ",nolz4"))
			return;
		draw_scene(r.ctx, &r.s, 3);
		fake_gud_arm(r.fake, (enum fake_fault)fault, 1);
		CHECK(present_all(&r) == 0 && pump(&r, 1, 2000), "fault %d: frame", fault);
		fake_gud_stats(r.fake, &st);
		CHECK(differences(&r, GUD_FORMAT_RGB888) == 0, "fault %d: %ld bytes differ", fault,
		      differences(&r, GUD_FORMAT_RGB888));
		CHECK(fault != FAKE_STALL_BULK || st.clear_halts == 1, "%u halts cleared",
		      st.clear_halts);
		/* 57600 bytes in 16384-byte bands: 4 bands, the first sent twice. */
		CHECK(st.set_buffers == 5 && st.bulks == 5, "fault %d: %u SET_BUFFERs, %u bulks",
		      fault, st.set_buffers, st.bulks);
		rig_close(&r);
	}
}

static void a_timed_out_transfer_is_sent_once_more(void)
{
	struct fake_gud_model m = model();
	struct fake_gud_stats st;
	struct rig r;

	if (!rig_open(&r, &m, NULL))
		return;
	draw_scene(r.ctx, &r.s, 4);
	fake_gud_arm(r.fake, FAKE_HOLD_BULK, 1);
	CHECK(present_all(&r) == 0, "present");
	CHECK(present_all(&r) == -EBUSY, "a second present while the flush is in flight");
	CHECK(pump(&r, 1, (int)GUD_BULK_TIMEOUT_MS + 3000), "frame after the timeout");
	fake_gud_stats(r.fake, &st);
	CHECK(differences(&r, GUD_FORMAT_RGB888) == 0 && st.discards == 1,
	      "%ld bytes differ, %u discarded", differences(&r, GUD_FORMAT_RGB888), st.discards);
	rig_close(&r);
}

static void unplugged_it_serves_on_and_replugged_it_redraws(void)
{
	struct fake_gud_model m = model();
	struct fake_gud_stats st;
	struct damage d;
	struct rig r;

	if (!rig_open(&r, &m, NULL))
		return;
	draw_scene(r.ctx, &r.s, 0);
	CHECK(present_all(&r) == 0 && pump(&r, 1, 2000), "first frame");
	/* Gone in the middle of the next flush. */
	draw_scene(r.ctx, &r.s, 1);
	fake_gud_arm(r.fake, FAKE_VANISH_BULK, 1);
	CHECK(present_all(&r) == 0 && pump(&r, 2, 2000), "the interrupted frame is reported");
	fake_gud_unplug(r.fake);
	/* Presents go on, reported at once. */
	for (int i = 2; i < 5; i++) {
		draw_scene(r.ctx, &r.s, i);
		damage_clear(&d);
		damage_add(&d, (struct raster_rect){0, 0, W / 2, H});
		CHECK(present(&r, &d) == 0 && r.seen.presented == (unsigned)i + 1,
		      "frame %d while unplugged: %u reported", i, r.seen.presented);
		idle(&r, 20);
	}
	idle(&r, 600);
	/* Back at another address: the whole latest frame, with no present. */
	fake_gud_replug(r.fake, next_addr++);
	uint64_t end = clock_now_ns() + 3000000000u;

	do {
		idle(&r, 50);
		fake_gud_stats(r.fake, &st);
	} while (clock_now_ns() < end && (!st.committed || differences(&r, GUD_FORMAT_RGB888)));
	CHECK(st.committed && st.display_on && differences(&r, GUD_FORMAT_RGB888) == 0,
	      "after replug: committed %d, %ld bytes differ", st.committed,
	      differences(&r, GUD_FORMAT_RGB888));
	CHECK(r.seen.presented == 5, "the redraw is not a client's frame: %u", r.seen.presented);
	/* And presents reach it again, once the redraw's last transfer is reported. */
	draw_scene(r.ctx, &r.s, 7);
	int ret;

	end = clock_now_ns() + 3000000000u;
	while ((ret = present_all(&r)) == -EBUSY && clock_now_ns() < end)
		idle(&r, 20);
	CHECK(ret == 0, "present after replug: %d", ret);
	CHECK(pump(&r, 6, 3000), "frame after replug");
	CHECK(differences(&r, GUD_FORMAT_RGB888) == 0, "%ld bytes differ",
	      differences(&r, GUD_FORMAT_RGB888));
	rig_close(&r);
}

/* The sysfs device removed while a bulk OUT waits: the flush ends, presents go on. */
static void removed_during_a_transfer_it_serves_on(void)
{
	struct fake_gud_model m = model();
	struct fake_gud_stats st;
	struct rig r;

	if (!rig_open(&r, &m, NULL))
		return;
	draw_scene(r.ctx, &r.s, 5);
	fake_gud_arm(r.fake, FAKE_HOLD_BULK, 1);
	CHECK(present_all(&r) == 0, "present");
	idle(&r, 50);
	fake_gud_unplug(r.fake);
	uint64_t t0 = clock_now_ns();

	CHECK(pump(&r, 1, (int)GUD_BULK_TIMEOUT_MS + 3000), "the interrupted frame is reported");
	printf("# reported %.0f ms after the removal\n", (double)(clock_now_ns() - t0) / 1e6);
	draw_scene(r.ctx, &r.s, 6);
	CHECK(present_all(&r) == 0 && r.seen.presented == 2,
	      "a frame while gone, reported at once");
	fake_gud_replug(r.fake, next_addr++);
	uint64_t end = clock_now_ns() + 3000000000u;

	do {
		idle(&r, 50);
		fake_gud_stats(r.fake, &st);
	} while (clock_now_ns() < end && (!st.committed || differences(&r, GUD_FORMAT_RGB888)));
	CHECK(differences(&r, GUD_FORMAT_RGB888) == 0, "after replug: %ld bytes differ",
	      differences(&r, GUD_FORMAT_RGB888));
	rig_close(&r);
}

static void blank_and_brightness_reach_the_device(void)
{
	struct fake_gud_model m = model();
	struct fake_gud_stats st;
	struct rig r;

	m.backlight = true;
	m.kernel_driver = true;
	m.flags = GUD_DISPLAY_FLAG_STATUS_ON_SET;
	if (!rig_open(&r, &m, NULL))
		return;
	fake_gud_stats(r.fake, &st);
	CHECK(st.detached, "the bound kernel driver was detached");
	CHECK(gud->blank(r.b, true) == 0, "blank");
	fake_gud_stats(r.fake, &st);
	CHECK(!st.display_on, "display off");
	CHECK(gud->blank(r.b, false) == 0, "unblank");
	fake_gud_stats(r.fake, &st);
	CHECK(st.display_on, "display on");
	CHECK(gud->set_brightness(r.b, 40) == 0, "brightness");
	fake_gud_stats(r.fake, &st);
	CHECK(st.brightness == 40, "brightness %u", st.brightness);
	CHECK(gud->set_brightness(r.b, 101) == -EINVAL, "101 refused");
	rig_close(&r);

	m.backlight = false;
	if (!rig_open(&r, &m, NULL))
		return;
	CHECK(gud->set_brightness(r.b, 40) == -ENOTSUP, "no backlight property");
	rig_close(&r);
}

static void a_mode_and_devices_it_cannot_use_are_refused(void)
{
	struct fake_gud_model m = model();
	struct backend_listener l = {on_presented, NULL};
	UMockdevTestbed *tb = umockdev_testbed_new();
	struct fake_gud *f = fake_gud_new(tb, &m, next_addr++);
	struct backend *b;

	b = gud->create(",640x480", &l);
	CHECK(!b, "a mode the device lacks");
	gud->destroy(b);
	b = gud->create("16d0:10a9", &l);
	CHECK(!b, "another VID:PID");
	gud->destroy(b);
	b = gud->create(",320x240", &l);
	struct backend_desc desc = {0};

	if (b)
		gud->describe(b, &desc);
	CHECK(b && desc.width == 320 && desc.height == 240, "a listed mode: %ux%u", desc.width,
	      desc.height);
	gud->destroy(b);
	fake_gud_free(f);
	g_object_unref(tb);
}

int main(void)
{
	log_set_level(getenv("TEST_LOG_DEBUG") ? LOG_LEVEL_DEBUG : LOG_LEVEL_ERROR);
	RUN(every_format_shows_whole_and_partial_frames);
	RUN(lz4_when_offered_and_wanted);
	RUN(status_errors_are_retried_once_then_reported);
	RUN(busy_is_asked_again_and_full_update_sends_whole_frames);
	RUN(stalls_and_short_writes_are_sent_again);
	RUN(a_timed_out_transfer_is_sent_once_more);
	RUN(unplugged_it_serves_on_and_replugged_it_redraws);
	RUN(removed_during_a_transfer_it_serves_on);
	RUN(blank_and_brightness_reach_the_device);
	RUN(a_mode_and_devices_it_cannot_use_are_refused);
	return check_done();
}
