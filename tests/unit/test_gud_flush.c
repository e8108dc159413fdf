/* SPDX-License-Identifier: MIT */
/*
 * The GUD flush plan (daemon/backends/gud_flush.c). Every band of every plan
 * for random damage, formats, buffer sizes and LZ4 on or off is decoded
 * (LZ4_decompress_safe) and painted into a device image, pixel values
 * unpacked from the bytes by the formats' definitions; every damaged pixel
 * must be painted and every painted one equal the frame's pixel converted by
 * the references here (luma in double for R8 and R1, rounding in double for
 * RGB332). Bands never exceed the device's buffer; the rectangles plan never
 * costs more than the one bounding rectangle plus one GUD_FLUSH_RECT_COST;
 * far damage goes as separate rectangles and moves fewer bytes.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lz4.h>

#define RNG_SEED 0x6e5d13ull
#include "../check.h"
#include "../rng.h"
#include "damage.h"
#include "gud_flush.h"

static const uint8_t all_formats[] = {
	GUD_FORMAT_R1,	   GUD_FORMAT_R8,     GUD_FORMAT_XRGB1111, GUD_FORMAT_RGB332,
	GUD_FORMAT_RGB565, GUD_FORMAT_RGB888, GUD_FORMAT_XRGB8888, GUD_FORMAT_ARGB8888,
};
#define NFORMATS (sizeof(all_formats) / sizeof(all_formats[0]))

static double luma601(uint32_t p)
{
	return 0.299 * (p >> 16 & 0xff) + 0.587 * (p >> 8 & 0xff) + 0.114 * (p & 0xff);
}

static uint32_t round_to(uint32_t v, uint32_t max)
{
	return (uint32_t)lround(v * (double)max / 255.0);
}

/*
 * The device's value of pixel p, from the formats' definitions; -1 where
 * the integer converter may lawfully differ (R1 with luma within 1 of the
 * threshold), tol the allowed difference (R8: 1).
 */
static int64_t reference(uint8_t format, uint32_t p)
{
	uint32_t r = p >> 16 & 0xff, g = p >> 8 & 0xff, b = p & 0xff;
	double y = luma601(p);

	switch (format) {
	case GUD_FORMAT_R1:
		return fabs(y - 127.5) < 1.0 ? -1 : y >= 127.5;
	case GUD_FORMAT_R8:
		return lround(y);
	case GUD_FORMAT_XRGB1111:
		return (r >= 128) << 2 | (g >= 128) << 1 | (b >= 128);
	case GUD_FORMAT_RGB332:
		return round_to(r, 7) << 5 | round_to(g, 7) << 2 | round_to(b, 3);
	case GUD_FORMAT_RGB565:
		return round_to(r, 31) << 11 | round_to(g, 63) << 5 | round_to(b, 31);
	case GUD_FORMAT_RGB888:
		return p & 0xffffff;
	case GUD_FORMAT_XRGB8888:
		return p & 0xffffff;
	case GUD_FORMAT_ARGB8888:
		return 0xff000000u | p;
	}
	return -2;
}

/* Pixel x of a packed row of format, unpacked from its bytes (little-endian). */
static uint32_t unpack(uint8_t format, const uint8_t *row, uint32_t x)
{
	unsigned bits = gud_format_bits(format);
	uint32_t v = 0;

	if (bits < 8) {
		unsigned per = 8 / bits, shift = (per - 1 - x % per) * bits;

		return (uint32_t)(row[x / per] >> shift) & ((1u << bits) - 1);
	}
	for (unsigned i = 0; i < bits / 8; i++)
		v |= (uint32_t)row[(size_t)x * (bits / 8) + i] << (8 * i);
	return v;
}

static bool close_enough(uint8_t format, int64_t want, uint32_t got)
{
	if (want == -1)
		return true;
	if (format == GUD_FORMAT_R8)
		return llabs(want - (int64_t)got) <= 1;
	return want == (int64_t)got;
}

static void every_pixel_converts_like_its_reference(void)
{
	enum { N = 1 << 14 };
	static uint32_t src[N];
	static uint8_t dst[N * 4];

	for (size_t i = 0; i < N; i++)
		src[i] = (uint32_t)(rnd() * 4294967296.0);
	/* The extremes and the R1 threshold's neighbours. */
	src[0] = 0;
	src[1] = 0xffffffff;
	src[2] = 0x808080;
	src[3] = 0x7f7f7f;
	for (size_t f = 0; f < NFORMATS; f++) {
		uint8_t format = all_formats[f];
		struct raster_rect r = {0, 0, N, 1};
		int bad = 0;

		gud_convert_rect(format, dst, src, N, r);
		for (uint32_t x = 0; x < N; x++) {
			int64_t want = reference(format, src[x]);
			uint32_t got = unpack(format, dst, x);

			if (!close_enough(format, want, got) && bad++ < 3)
				CHECK(0, "%s pixel %06x: got %x, want %llx",
				      gud_format_name(format), src[x], got, (long long)want);
		}
		CHECK(bad == 0, "%s: %d pixels off", gud_format_name(format), bad);
	}
}

/* A frame with flat areas (which LZ4 shrinks) and noise (which it cannot). */
static void fill_frame(uint32_t *frame, int w, int h)
{
	for (int y = 0; y < h; y++) {
		for (int x = 0; x < w; x++) {
			uint32_t v = (uint32_t)(rnd() * 4294967296.0);

			frame[y * w + x] =
				(x / 16 + y / 16) % 3 == 0 ? v : 0x00204080u * ((x / 32) & 3);
		}
	}
}

struct image {
	uint32_t *v; /* device values, one a pixel */
	uint8_t *painted;
	int w, h;
};

/* Decode every band of plan into img; false (with a message) on any malformed band. */
static bool paint(const struct gud_flush_plan *plan, const struct gud_flush_params *p,
		  struct image *img)
{
	uint32_t limit = p->max_buffer_size ? p->max_buffer_size : GUD_FLUSH_MAX_BUFFER;
	uint8_t *raw = malloc(limit);
	bool ok = raw != NULL;

	for (size_t i = 0; ok && i < plan->nbands; i++) {
		const struct gud_flush_band *b = &plan->band[i];
		const struct gud_set_buffer *q = &b->req;
		size_t pitch = gud_format_pitch(p->format, q->width);
		const uint8_t *bytes = plan->data + b->offset;

		ok = q->length == pitch * q->height && q->length <= limit && q->width &&
		     q->height && q->x + q->width <= p->width && q->y + q->height <= p->height &&
		     q->x % gud_format_block(p->format) == 0;
		CHECK(ok, "band %zu: %ux%u at %u,%u, %u bytes (limit %u)", i, q->width, q->height,
		      q->x, q->y, q->length, limit);
		if (ok && q->compression == GUD_COMPRESSION_LZ4) {
			int n = LZ4_decompress_safe((const char *)bytes, (char *)raw,
						    (int)q->compressed_length, (int)q->length);

			ok = p->lz4 && n == (int)q->length && q->compressed_length < q->length &&
			     b->size == q->compressed_length;
			CHECK(ok, "band %zu: LZ4 %u -> %d of %u", i, q->compressed_length, n,
			      q->length);
			bytes = raw;
		} else if (ok) {
			ok = q->compression == 0 && b->size == q->length;
			CHECK(ok, "band %zu: compression %u, size %zu", i, q->compression, b->size);
		}
		for (uint32_t y = 0; ok && y < q->height; y++) {
			for (uint32_t x = 0; x < q->width; x++) {
				size_t at = (size_t)(q->y + y) * (size_t)img->w + q->x + x;

				img->v[at] = unpack(p->format, bytes + y * pitch, x);
				img->painted[at] = 1;
			}
		}
	}
	free(raw);
	return ok;
}

/* Damaged pixels painted; painted pixels the frame's, converted. */
static int compare(const struct image *img, const uint32_t *frame, const struct damage *d,
		   uint8_t format)
{
	int bad = 0;

	for (size_t k = 0; k < d->n; k++) {
		for (int y = d->r[k].y0; y < d->r[k].y1; y++) {
			for (int x = d->r[k].x0; x < d->r[k].x1; x++)
				bad += !img->painted[y * img->w + x];
		}
	}
	for (int i = 0; i < img->w * img->h; i++) {
		if (img->painted[i])
			bad += !close_enough(format, reference(format, frame[i]), img->v[i]);
	}
	return bad;
}

static struct raster_rect random_rect(int w, int h)
{
	int x0 = rnd_int(0, w - 1), y0 = rnd_int(0, h - 1);
	int x1 = rnd_int(x0 + 1, rnd() < 0.7 ? rect_min(w, x0 + 40) : w);
	int y1 = rnd_int(y0 + 1, rnd() < 0.7 ? rect_min(h, y0 + 40) : h);

	return (struct raster_rect){x0, y0, x1, y1};
}

static void random_damage_decodes_to_the_frame(void)
{
	enum { W = 203, H = 117 };
	static uint32_t frame[W * H], values[W * H];
	static uint8_t painted[W * H];
	struct gud_flush_plan plan = {0}, bound = {0};
	struct image img = {values, painted, W, H};
	int failures = 0, separate = 0, compressed = 0;

	for (int round = 0; round < 400 && failures < 5; round++) {
		struct gud_flush_params p = {
			.format = all_formats[rnd_int(0, NFORMATS - 1)],
			.width = W,
			.height = H,
			.max_buffer_size = rnd() < 0.2 ? 0 : (uint32_t)rnd_int(4, 20000),
			.lz4 = rnd() < 0.5,
		};
		struct damage d;

		fill_frame(frame, W, H);
		damage_clear(&d);
		for (int n = rnd_int(1, 20); n > 0; n--)
			damage_add(&d, random_rect(W, H));
		memset(painted, 0, sizeof(painted));
		int ret = gud_flush_plan_build(&plan, &p, frame, W, &d);

		CHECK(ret == 0, "build: %d", ret);
		if (ret || !paint(&plan, &p, &img) || compare(&img, frame, &d, p.format)) {
			failures++;
			CHECK(0, "round %d: %s, buffer %u, lz4 %d: bands or pixels wrong", round,
			      gud_format_name(p.format), p.max_buffer_size, p.lz4);
			continue;
		}
		p.mode = GUD_FLUSH_BOUNDING;
		memset(painted, 0, sizeof(painted));
		ret = gud_flush_plan_build(&bound, &p, frame, W, &d);
		CHECK(ret == 0 && bound.nrects == 1 && paint(&bound, &p, &img) &&
			      compare(&img, frame, &d, p.format) == 0,
		      "round %d: the bounding plan is wrong", round);
		CHECK(plan.pixel_bytes + plan.nrects * GUD_FLUSH_RECT_COST <=
			      bound.pixel_bytes + GUD_FLUSH_RECT_COST,
		      "round %d: %zu rectangles of %llu bytes cost more than the bounding %llu",
		      round, plan.nrects, (unsigned long long)plan.pixel_bytes,
		      (unsigned long long)bound.pixel_bytes);
		/* Compressed, the plan kept costs no more than the bounding one would. */
		CHECK(!p.lz4 || plan.bulk_bytes + plan.nbands * GUD_FLUSH_RECT_COST <=
					bound.bulk_bytes + bound.nbands * GUD_FLUSH_RECT_COST,
		      "round %d: LZ4, %llu bytes in %zu bands cost more than the bounding %llu in %zu",
		      round, (unsigned long long)plan.bulk_bytes, plan.nbands,
		      (unsigned long long)bound.bulk_bytes, bound.nbands);
		separate += plan.nrects > 1;
		compressed += plan.bulk_bytes < plan.pixel_bytes;
	}
	/* The random sets must have exercised both choices and LZ4. */
	CHECK(separate > 20 && compressed > 20, "%d plans with several rectangles, %d compressed",
	      separate, compressed);
	gud_flush_plan_finish(&plan);
	gud_flush_plan_finish(&bound);
}

static void far_damage_goes_apart_and_near_damage_merges(void)
{
	enum { W = 640, H = 480 };
	static uint32_t frame[W * H];
	struct gud_flush_params p = {GUD_FORMAT_RGB565, W, H, 0, false, GUD_FLUSH_RECTS};
	struct gud_flush_plan plan = {0}, bound = {0};
	struct damage d;

	damage_clear(&d);
	damage_add(&d, (struct raster_rect){0, 0, 16, 16});
	damage_add(&d, (struct raster_rect){W - 16, H - 16, W, H});
	CHECK(gud_flush_plan_build(&plan, &p, frame, W, &d) == 0 && plan.nrects == 2 &&
		      plan.pixel_bytes == 2 * 16 * 16 * 2,
	      "far corners: %zu rectangles, %llu bytes", plan.nrects,
	      (unsigned long long)plan.pixel_bytes);
	p.mode = GUD_FLUSH_BOUNDING;
	CHECK(gud_flush_plan_build(&bound, &p, frame, W, &d) == 0 &&
		      bound.pixel_bytes == (uint64_t)W * H * 2,
	      "bounding: %llu bytes", (unsigned long long)bound.pixel_bytes);
	/* Two squares 4 pixels apart: the 4 x 16 gap costs less than a transfer. */
	p.mode = GUD_FLUSH_RECTS;
	damage_clear(&d);
	damage_add(&d, (struct raster_rect){100, 100, 116, 116});
	damage_add(&d, (struct raster_rect){120, 100, 136, 116});
	CHECK(gud_flush_plan_build(&plan, &p, frame, W, &d) == 0 && plan.nrects == 1 &&
		      plan.nbands == 1 && plan.band[0].req.width == 36,
	      "near squares: %zu rectangles", plan.nrects);
	gud_flush_plan_finish(&plan);
	gud_flush_plan_finish(&bound);
}

static void bands_fit_the_buffer_even_below_one_row(void)
{
	enum { W = 100, H = 10 };
	static uint32_t frame[W * H];
	struct gud_flush_params p = {GUD_FORMAT_XRGB8888, W, H, 150, false, GUD_FLUSH_RECTS};
	struct gud_flush_plan plan = {0};
	struct damage d;
	bool fits = true;

	damage_clear(&d);
	damage_add(&d, (struct raster_rect){0, 0, W, H});
	CHECK(gud_flush_plan_build(&plan, &p, frame, W, &d) == 0, "build");
	for (size_t i = 0; i < plan.nbands; i++)
		fits = fits && plan.band[i].req.length <= 150 &&
		       plan.band[i].req.width == 37 - (plan.band[i].req.x == 74 ? 11 : 0);
	/* 37 pixels (148 bytes) a strip, 3 strips, one row each. */
	CHECK(fits && plan.nbands == 30 && plan.pixel_bytes == W * H * 4, "%zu bands, %llu bytes",
	      plan.nbands, (unsigned long long)plan.pixel_bytes);
	gud_flush_plan_finish(&plan);
}

static void lz4_only_when_smaller(void)
{
	enum { W = 64, H = 64 };
	static uint32_t flat[W * H], noise[W * H];
	struct gud_flush_params p = {GUD_FORMAT_XRGB8888, W, H, 0, true, GUD_FLUSH_RECTS};
	struct gud_flush_plan plan = {0};
	struct damage d;

	for (int i = 0; i < W * H; i++) {
		flat[i] = 0x123456;
		noise[i] = (uint32_t)(rnd() * 16777216.0);
	}
	damage_clear(&d);
	damage_add(&d, (struct raster_rect){0, 0, W, H});
	CHECK(gud_flush_plan_build(&plan, &p, flat, W, &d) == 0 &&
		      plan.band[0].req.compression == GUD_COMPRESSION_LZ4 &&
		      plan.bulk_bytes < plan.pixel_bytes / 50,
	      "flat: %llu of %llu bytes", (unsigned long long)plan.bulk_bytes,
	      (unsigned long long)plan.pixel_bytes);
	CHECK(gud_flush_plan_build(&plan, &p, noise, W, &d) == 0 &&
		      plan.band[0].req.compression == 0 && plan.bulk_bytes == plan.pixel_bytes,
	      "noise: compression %u", plan.band[0].req.compression);
	gud_flush_plan_finish(&plan);
}

/*
 * With LZ4, two far corners of a flat frame go as the one bounding
 * rectangle, which compresses to less than a second transfer costs; with
 * noise between them, as two rectangles.
 */
static void lz4_weighs_the_bounding_rectangle_compressed(void)
{
	enum { W = 320, H = 240 };
	static uint32_t frame[W * H];
	struct gud_flush_params p = {GUD_FORMAT_RGB565, W, H, 0, true, GUD_FLUSH_RECTS};
	struct gud_flush_plan plan = {0};
	struct damage d;

	for (int i = 0; i < W * H; i++)
		frame[i] = 0x203040;
	damage_clear(&d);
	damage_add(&d, (struct raster_rect){0, 0, 16, 16});
	damage_add(&d, (struct raster_rect){W - 16, H - 16, W, H});
	CHECK(gud_flush_plan_build(&plan, &p, frame, W, &d) == 0 && plan.nrects == 1 &&
		      plan.band[0].req.width == W && plan.bulk_bytes < 2 * GUD_FLUSH_RECT_COST,
	      "flat: %zu rectangles, %llu bytes", plan.nrects, (unsigned long long)plan.bulk_bytes);
	for (int i = 0; i < W * H; i++)
		frame[i] = (uint32_t)(rnd() * 16777216.0);
	CHECK(gud_flush_plan_build(&plan, &p, frame, W, &d) == 0 && plan.nrects == 2 &&
		      plan.bulk_bytes <= 2 * 16 * 16 * 2,
	      "noise: %zu rectangles, %llu bytes", plan.nrects, (unsigned long long)plan.bulk_bytes);
	gud_flush_plan_finish(&plan);
}

static void bad_parameters_are_refused(void)
{
	static uint32_t frame[16 * 16];
	struct gud_flush_params p = {GUD_FORMAT_RGB565, 16, 16, 0, false, GUD_FLUSH_RECTS};
	struct gud_flush_plan plan = {0};
	struct damage d;

	damage_clear(&d);
	d.n = 1;
	d.r[0] = (struct raster_rect){8, 8, 17, 12};
	CHECK(gud_flush_plan_build(&plan, &p, frame, 16, &d) == -EINVAL && plan.nbands == 0,
	      "damage past the mode");
	d.r[0] = (struct raster_rect){-1, 0, 4, 4};
	CHECK(gud_flush_plan_build(&plan, &p, frame, 16, &d) == -EINVAL, "damage left of it");
	d.r[0] = (struct raster_rect){0, 0, 4, 4};
	p.format = 0x42;
	CHECK(gud_flush_plan_build(&plan, &p, frame, 16, &d) == -EINVAL, "unknown format");
	p.format = GUD_FORMAT_RGB565;
	p.max_buffer_size = 1;
	CHECK(gud_flush_plan_build(&plan, &p, frame, 16, &d) == -EINVAL, "a buffer under a pixel");
	p.max_buffer_size = 2;
	CHECK(gud_flush_plan_build(&plan, &p, frame, 16, &d) == 0 && plan.nbands == 16,
	      "a buffer of one pixel: %zu bands", plan.nbands);
	d.n = 0;
	CHECK(gud_flush_plan_build(&plan, &p, frame, 16, &d) == 0 && plan.nbands == 0,
	      "no damage, no bands");
	gud_flush_plan_finish(&plan);
}

static void format_names_round_trip(void)
{
	for (size_t f = 0; f < NFORMATS; f++)
		CHECK(gud_format_parse(gud_format_name(all_formats[f])) == all_formats[f], "%s",
		      gud_format_name(all_formats[f]));
	CHECK(gud_format_parse("rgba") == 0 && gud_format_name(0x42) == NULL, "unknown names");
	CHECK(gud_format_pitch(GUD_FORMAT_R1, 9) == 2 &&
		      gud_format_pitch(GUD_FORMAT_XRGB1111, 3) == 2 &&
		      gud_format_pitch(GUD_FORMAT_RGB888, 3) == 9,
	      "pitches");
}

int main(void)
{
	RUN(every_pixel_converts_like_its_reference);
	RUN(random_damage_decodes_to_the_frame);
	RUN(far_damage_goes_apart_and_near_damage_merges);
	RUN(bands_fit_the_buffer_even_below_one_row);
	RUN(lz4_only_when_smaller);
	RUN(lz4_weighs_the_bounding_rectangle_compressed);
	RUN(bad_parameters_are_refused);
	RUN(format_names_round_trip);
	return check_done();
}
