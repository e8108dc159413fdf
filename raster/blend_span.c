/* SPDX-License-Identifier: MIT */
/*
 * SRC_OVER of a translucent solid colour over long runs: the arithmetic
 * of blend_mul4, sixteen pixels a step in AVX-512 where the CPU has it
 * (F and BW) and the run is 64 pixels or more, else eight in AVX2 where
 * it has that (asked once a run, a load and a test each), else
 * blend_span4's four. All give blend_pixel's result bit for bit.
 */
#include "blend.h"

#if defined(__x86_64__) || defined(__i386__)
/* blend_span4 eight pixels a step: n >= 8; the last eight as its last four. */
__attribute__((target("avx2"))) static void span_avx2(uint32_t *d, int32_t n, uint32_t src)
{
	const blend_w16 a = (blend_w16){ 0 } + (uint16_t)(255 - (src >> 24));

	BLEND_SPAN_STEPS(blend_w8, 8, blend_mul8, d, n, a, src);
}

/* blend_span4 sixteen pixels a step: n >= 16; the last sixteen as its last four. */
__attribute__((target("avx512f,avx512bw"))) void blend_span16(uint32_t *d, int32_t n, uint32_t src)
{
	blend_span16_inline(d, n, src);
}

/*
 * Runs at least this long take blend_span16 where the CPU has AVX-512:
 * below it, AVX2's eight a step are faster (aliased triangles' runs).
 */
#define SPAN16_LONG 64

void blend_span_long(uint32_t *d, int32_t n, uint32_t src)
{
	if (n >= SPAN16_LONG && __builtin_cpu_supports("avx512bw"))
		blend_span16(d, n, src);
	else if (__builtin_cpu_supports("avx2"))
		span_avx2(d, n, src);
	else
		blend_span4(d, n, src);
}
#else
void blend_span_long(uint32_t *d, int32_t n, uint32_t src)
{
	blend_span4(d, n, src);
}
#endif
