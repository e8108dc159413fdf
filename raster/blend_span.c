/* SPDX-License-Identifier: MIT */
/*
 * SRC_OVER of a translucent solid colour over long runs: the arithmetic
 * of blend_mul4, eight pixels a step in AVX2 where the CPU has it (asked
 * once a run, a load and a test), else blend_span4's four. Both give
 * blend_pixel's result bit for bit.
 */
#include "blend.h"

#if defined(__x86_64__) || defined(__i386__)
/* blend_span4 eight pixels a step: n >= 8; the last eight as its last four. */
__attribute__((target("avx2"))) static void span_avx2(uint32_t *d, int32_t n, uint32_t src)
{
	const blend_w16 a = (blend_w16){ 0 } + (uint16_t)(255 - (src >> 24));
	blend_w8 v, last;
	int32_t i = 0;

	memcpy(&last, d + n - 8, sizeof(last));
	last = blend_mul8(last, a) + src;
	for (; i + 8 < n; i += 8) {
		memcpy(&v, d + i, sizeof(v));
		v = blend_mul8(v, a) + src;
		memcpy(d + i, &v, sizeof(v));
	}
	memcpy(d + n - 8, &last, sizeof(last));
}

void blend_span_long(uint32_t *d, int32_t n, uint32_t src)
{
	if (__builtin_cpu_supports("avx2"))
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
