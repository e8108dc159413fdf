/* SPDX-License-Identifier: MIT */
/*
 * SRC_OVER of a translucent solid colour over long runs: the arithmetic
 * of blend_mul4, eight pixels a step in AVX2 where the CPU has it (asked
 * once a run, a load and a test), else blend_span4's four. Both give
 * blend_pixel's result bit for bit.
 */
#include "blend.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

typedef uint32_t span_v8 __attribute__((vector_size(32)));
typedef uint16_t span_v16 __attribute__((vector_size(32)));

/* blend_mul4's arithmetic on eight pixels, and src added. */
__attribute__((target("avx2"))) static inline span_v8 over8(span_v8 x, span_v16 a, uint32_t src)
{
	const __m256i k = (__m256i)((span_v16){ 0 } + 257);
	__m256i rb = (__m256i)(((span_v16)x & 0xff) * a + 0x80);
	__m256i ag = (__m256i)(((span_v16)x >> 8) * a + 0x80);

	rb = _mm256_mulhi_epu16(rb, k);
	ag = _mm256_slli_epi16(_mm256_mulhi_epu16(ag, k), 8);
	return (span_v8)_mm256_or_si256(rb, ag) + src;
}

/* blend_span4 eight pixels a step: n >= 8; the last eight as its last four. */
__attribute__((target("avx2"))) static void span_avx2(uint32_t *d, int32_t n, uint32_t src)
{
	const span_v16 a = (span_v16){ 0 } + (uint16_t)(255 - (src >> 24));
	span_v8 v, last;
	int32_t i = 0;

	memcpy(&last, d + n - 8, sizeof(last));
	last = over8(last, a, src);
	for (; i + 8 < n; i += 8) {
		memcpy(&v, d + i, sizeof(v));
		v = over8(v, a, src);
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
