// SPDX-License-Identifier: MIT
/*
 * A layer's extra buffers (daemon/buffers.c): none holds memory before its
 * first use; each is allocated of the surface's size with its first value
 * in every byte of it (depth FLT_MAX, stencil 0, mask 255, accumulation
 * 0.0f), counted per kind at its bytes a pixel (4, 1, 1, 16), kept by a
 * second use, made again for another size, freed by exactly the
 * PROTO_BUFFER_* bits named and all at once; missing names what a use
 * would allocate; the running total buffers_bytes equals a recount of
 * every kind (buffers_held) and the test's own sum after random sequences
 * of allocations, sizes, frees and finishes.
 */
#include <float.h>
#include <string.h>

#define RNG_SEED 0x6275666665727331ull

#include "../check.h"
#include "../rng.h"
#include "buffers.h"

static const uint32_t kinds[4] = {PROTO_BUFFER_DEPTH, PROTO_BUFFER_STENCIL, PROTO_BUFFER_MASK,
				  PROTO_BUFFER_ACCUM};
static const uint64_t per_pixel[4] = {4, 1, 1, 16};

static void nothing_before_first_use(void)
{
	struct layer_buffers b = {0};

	CHECK(buffers_bytes(&b) == 0 && buffers_kinds(&b) == 0, "empty buffers hold memory");
	for (int i = 0; i < 4; i++)
		CHECK(buffers_held(&b, kinds[i]) == 0 &&
			      buffers_missing(&b, kinds[i], 5, 3) == kinds[i],
		      "%s not missing", buffers_kind_name(kinds[i]));
	CHECK(buffers_missing(&b, 0, 5, 3) == 0, "nothing named, something missing");
	CHECK(buffers_kind_bytes(0, 5, 3) == 0 &&
		      buffers_kind_bytes(PROTO_BUFFER_DEPTH | PROTO_BUFFER_MASK, 5, 3) == 0,
	      "bytes of what is not one kind");
	buffers_finish(&b);
}

/* Whether every pixel of the buffer of kind, stride included, holds its first value. */
static bool first_values(const struct layer_buffers *b, uint32_t kind, int32_t w, int32_t h)
{
	bool ok = true;

	for (int32_t y = 0; y < h; y++) {
		for (int32_t x = 0; x < w; x++) {
			if (kind == PROTO_BUFFER_DEPTH)
				ok = ok && b->depth.z[y * b->depth.stride + x] == FLT_MAX;
			else if (kind == PROTO_BUFFER_STENCIL)
				ok = ok && b->stencil.v[y * b->stencil.stride + x] == 0;
			else if (kind == PROTO_BUFFER_MASK)
				ok = ok && b->mask.a[y * b->mask.stride + x] == 255;
			else
				for (int c = 0; c < 4; c++)
					ok = ok &&
					     b->accum.rgba[y * b->accum.stride + 4 * x + c] == 0.0f;
		}
	}
	return ok;
}

static void each_kind_alone_with_its_first_value(void)
{
	for (int i = 0; i < 4; i++) {
		struct layer_buffers b = {0};
		uint32_t k = kinds[i];

		CHECK(buffers_alloc(&b, k, 7, 5) == 0, "%s not allocated", buffers_kind_name(k));
		CHECK(buffers_kinds(&b) == k, "%s brought 0x%x", buffers_kind_name(k),
		      buffers_kinds(&b));
		CHECK(buffers_kind_bytes(k, 7, 5) == per_pixel[i] * 35 &&
			      buffers_held(&b, k) == per_pixel[i] * 35 &&
			      buffers_bytes(&b) == per_pixel[i] * 35 &&
			      buffers_held(&b, PROTO_BUFFER_ALL & ~k) == 0,
		      "%s counted as %llu bytes", buffers_kind_name(k),
		      (unsigned long long)buffers_bytes(&b));
		CHECK(first_values(&b, k, 7, 5), "%s not at its first value everywhere",
		      buffers_kind_name(k));
		CHECK(buffers_missing(&b, k, 7, 5) == 0 && buffers_missing(&b, k, 8, 5) == k,
		      "%s: missing wrong", buffers_kind_name(k));
		buffers_finish(&b);
		CHECK(buffers_kinds(&b) == 0 && buffers_bytes(&b) == 0, "finish kept %s",
		      buffers_kind_name(k));
	}
}

static void sizes_and_strides_are_the_surfaces(void)
{
	struct layer_buffers b = {0};

	CHECK(buffers_alloc(&b, PROTO_BUFFER_ALL, 9, 4) == 0, "all four");
	CHECK(b.depth.width == 9 && b.depth.height == 4 && b.depth.stride >= 9 &&
		      b.stencil.width == 9 && b.stencil.height == 4 && b.stencil.stride >= 9 &&
		      b.mask.width == 9 && b.mask.height == 4 && b.mask.stride >= 9 &&
		      b.accum.width == 9 && b.accum.height == 4 && b.accum.stride >= 36,
	      "a buffer not of the surface's size");
	CHECK(buffers_bytes(&b) == (4 + 1 + 1 + 16) * 36ull, "all four counted as %llu",
	      (unsigned long long)buffers_bytes(&b));
	buffers_finish(&b);
}

static void a_second_use_keeps_the_values(void)
{
	struct layer_buffers b = {0};
	uint8_t *v;

	CHECK(buffers_alloc(&b, PROTO_BUFFER_STENCIL | PROTO_BUFFER_ACCUM, 6, 6) == 0, "alloc");
	v = b.stencil.v;
	v[7] = 42;
	b.accum.rgba[3] = 0.5f;
	CHECK(buffers_alloc(&b, PROTO_BUFFER_STENCIL | PROTO_BUFFER_MASK, 6, 6) == 0, "again");
	CHECK(b.stencil.v == v && v[7] == 42 && b.accum.rgba[3] == 0.5f,
	      "a second use made a buffer again");
	CHECK(buffers_kinds(&b) == (PROTO_BUFFER_STENCIL | PROTO_BUFFER_MASK | PROTO_BUFFER_ACCUM),
	      "the mask not added beside the others");
	/* another size: made again, at its first value */
	CHECK(buffers_alloc(&b, PROTO_BUFFER_STENCIL, 3, 2) == 0 && b.stencil.width == 3 &&
		      first_values(&b, PROTO_BUFFER_STENCIL, 3, 2) &&
		      buffers_held(&b, PROTO_BUFFER_STENCIL) == 6,
	      "a buffer of another size kept");
	buffers_finish(&b);
}

static void free_by_exactly_the_bits_named(void)
{
	for (uint32_t bits = 0; bits <= PROTO_BUFFER_ALL; bits++) {
		struct layer_buffers b = {0};
		uint64_t left = 0;

		CHECK(buffers_alloc(&b, PROTO_BUFFER_ALL, 4, 4) == 0, "alloc");
		/* values a buffer made again must not keep */
		b.depth.z[15] = 1, b.stencil.v[15] = 1, b.mask.a[15] = 1, b.accum.rgba[63] = 1;
		buffers_free(&b, bits | ~PROTO_BUFFER_ALL);
		for (int i = 0; i < 4; i++)
			left += bits & kinds[i] ? 0 : per_pixel[i] * 16;
		CHECK(buffers_kinds(&b) == (PROTO_BUFFER_ALL & ~bits) && buffers_bytes(&b) == left,
		      "freeing 0x%x left 0x%x, %llu bytes", bits, buffers_kinds(&b),
		      (unsigned long long)buffers_bytes(&b));
		CHECK(buffers_alloc(&b, bits, 4, 4) == 0 && buffers_kinds(&b) == PROTO_BUFFER_ALL,
		      "0x%x not allocated again", bits);
		for (int i = 0; i < 4; i++)
			CHECK(!(bits & kinds[i]) || first_values(&b, kinds[i], 4, 4),
			      "%s came back with old values", buffers_kind_name(kinds[i]));
		buffers_finish(&b);
	}
}

/* The bytes of the kinds present, summed from their sizes here. */
static uint64_t sum_of_sizes(const struct layer_buffers *b)
{
	const int32_t w[4] = {b->depth.width, b->stencil.width, b->mask.width, b->accum.width};
	const int32_t h[4] = {b->depth.height, b->stencil.height, b->mask.height, b->accum.height};
	uint64_t sum = 0;

	for (int i = 0; i < 4; i++)
		sum += buffers_kinds(b) & kinds[i] ? per_pixel[i] * (uint64_t)w[i] * (uint64_t)h[i] : 0;
	return sum;
}

static void running_total_equals_a_recount(void)
{
	for (int run = 0; run < 200; run++) {
		struct layer_buffers b = {0};

		for (int step = 0; step < 40; step++) {
			uint32_t bits = (uint32_t)rnd_int(0, 31);
			uint32_t w = (uint32_t)rnd_int(1, 9), h = (uint32_t)rnd_int(1, 9);
			int op = rnd_int(0, 9);

			if (op < 6)
				CHECK(buffers_alloc(&b, bits, w, h) == 0, "alloc 0x%x %ux%u", bits, w, h);
			else if (op < 9)
				buffers_free(&b, bits);
			else
				buffers_finish(&b);
			CHECK(buffers_bytes(&b) == buffers_held(&b, PROTO_BUFFER_ALL) &&
				      buffers_bytes(&b) == sum_of_sizes(&b),
			      "run %d step %d: total %llu, recount %llu, sizes %llu", run, step,
			      (unsigned long long)buffers_bytes(&b),
			      (unsigned long long)buffers_held(&b, PROTO_BUFFER_ALL),
			      (unsigned long long)sum_of_sizes(&b));
		}
		buffers_finish(&b);
		CHECK(buffers_bytes(&b) == 0, "run %d: %llu bytes after finish", run,
		      (unsigned long long)buffers_bytes(&b));
	}
}

int main(void)
{
	RUN(nothing_before_first_use);
	RUN(each_kind_alone_with_its_first_value);
	RUN(sizes_and_strides_are_the_surfaces);
	RUN(a_second_use_keeps_the_values);
	RUN(free_by_exactly_the_bits_named);
	RUN(running_total_equals_a_recount);
	return check_done();
}
