/* SPDX-License-Identifier: MIT */
/*
 * The sweep of a simple ring's band row (fill_exact.c), left to right over
 * its touched quads of four cells: the running sums of their covers by
 * shifted adds, their coverages in vector lanes, blended four pixels at a
 * time (under the other operators by blend_any_quad, one call a quad),
 * and the pixels between touched quads, of one coverage, as spans.
 * Where the CPU has AVX2 (asked once a band), a row onto pixels is swept
 * eight cells a step instead, under SRC_OVER and the operators that
 * blend_any_oct takes eight pixels at once (MULTIPLY, SCREEN, DST_OUT):
 * each aligned pair of quads with one of them touched at once, and under
 * SRC_OVER a translucent span of 16 pixels or more sixteen at a time
 * where the CPU has AVX-512 too. Where it has AVX-512 VBMI2, a SRC_OVER
 * band's touched pairs are listed first, row by row, 32 bits of pairs a
 * vpcompressw, and each row's pass over its list blends the pairs, two
 * in one AVX-512 step, and lists the spans between them without a branch
 * the cells decide (those of the bit by bit loop cost more than its
 * arithmetic), the spans filled after it; a band under MULTIPLY, SCREEN
 * or DST_OUT is listed so too, its pairs then blended one a call of
 * blend_any_oct (measured: MULTIPLY's frame of 100 polygons 3% faster
 * than by the bits). The untouched quad of a pair then gets
 * the coverage of the span it lies in, by the same arithmetic, so all
 * sweeps give the same pixels. A draw
 * through a target takes the same coverages as fragments (target.h), a
 * span or a touched quad (a pair under AVX2) a call, in place of its
 * scratch.
 */
#include <stddef.h>

#include "fill_band.h"
#include "target.h"

typedef int32_t quad_v4 __attribute__((vector_size(16)));

/*
 * Coverage 0 .. 255 of cells c .. c + 3 of a band's row, acc the sum of
 * the covers left of them in every lane, stepped past them; zeroes the
 * cells. Winding numbers 0 and 1 only: both rules agree.
 */
static inline blend_v4 quad_coverage(uint32_t *cover, uint32_t *area, int32_t c, blend_v4 *acc)
{
	const blend_v4 zero = { 0 };
	blend_v4 x, a;
	quad_v4 v, m;

	memcpy(&x, cover + c, sizeof(x));
	memcpy(&a, area + c, sizeof(a));
	memcpy(cover + c, &zero, sizeof(zero));
	memcpy(area + c, &zero, sizeof(zero));
	x += __builtin_shufflevector(x, zero, 4, 0, 1, 2);
	x += __builtin_shufflevector(x, zero, 4, 4, 0, 1);
	x += *acc;
	*acc = __builtin_shufflevector(x, x, 3, 3, 3, 3);
	v = (quad_v4)((x << (CELL_SHIFT + 1)) - a);
	m = v >> 31;
	v = (v ^ m) - m;
	m = v > (int32_t)FULL;
	v = (v & ~m) | ((int32_t)FULL & m);
	return (blend_v4)(((v << 8) - v + (int32_t)(FULL / 2)) >> (2 * CELL_SHIFT + 1));
}

/* Coverages a of cells c .. c + 3 one by one, those from xend on (right of the clip) left out. */
static void quad_pixels(const struct paint *p, uint32_t *d, uint8_t *m, int32_t c, blend_v4 a,
			int32_t xend)
{
	if (!m && p->op != RASTER_BLEND_SRC_OVER) {
		blend_any_quad(d + c, a, xend - c < 4 ? xend - c : 4, p->color, p->op);
		return;
	}
	for (int k = 0; k < 4 && c + k < xend; k++) {
		if (a[k] && m)
			m[c + k] = (uint8_t)a[k];
		else if (a[k])
			blend_op_pixel(d + c + k, p->color, a[k], p->op);
	}
}

/* Row r of band b: its cells, bits, and pixels (NULL for a8) or a8 coverage (NULL for pixels). */
struct brow {
	uint32_t *cover, *area;
	uint64_t *bits;
	uint32_t *dst;
	uint8_t *a8;
};

static inline struct brow brow_of(const struct band_rows *b, const struct paint *p, int32_t r)
{
	size_t c = (size_t)r * (size_t)b->stride;
	int32_t y = b->y0 + r;
	struct brow w = { b->cover + c, b->area + c, b->bits + (size_t)r * (size_t)b->words,
			  NULL, NULL };

	if (p->a8)
		w.a8 = p->a8 + (size_t)y * (size_t)p->a8_stride + b->x0;
	else
		w.dst = paint_row(p, y) + b->x0;
	return w;
}

static void row4(const struct brow *r, const struct paint *p, int32_t words, int32_t xend)
{
	blend_v4 s = (blend_v4){ 0 } + p->color, acc = { 0 };
	int32_t next = 0;
	bool four = !r->a8 && p->op == RASTER_BLEND_SRC_OVER;

	for (int32_t w = 0; w < words; w++) {
		for (uint64_t m = r->bits[w]; m; m &= m - 1) {
			int32_t c = (w * 64 + __builtin_ctzll(m)) * 4;
			int32_t stop = c < xend ? c : xend;
			blend_v4 a;

			if (stop > next && acc[0])
				cell_span(p, r->dst, r->a8, next, stop - next, acc[0]);
			a = quad_coverage(r->cover, r->area, c, &acc);
			if (four && c + 4 <= xend)
				blend_cover4(r->dst + c, a | a << 16, s);
			else
				quad_pixels(p, r->dst, r->a8, c, a, xend);
			next = c + 4;
		}
		r->bits[w] = 0;
	}
}

/*
 * The fragments of the span x .. end of row y at the running sum run, and
 * of the n (at most 8, those left of the clip) pixels of touched quads
 * from x at the coverages a: what the a8 sweep stores there (its zeros no
 * fragment), handed to the target as they are made.
 */
static inline void frag_span(const struct paint *p, int32_t y, int32_t x, int32_t end,
			     uint32_t run)
{
	uint32_t cov = cell_coverage(run << (CELL_SHIFT + 1), p->evenodd);

	if (cov)
		target_frags_span(p->frags, y, x, end, cov);
}

static inline void frag_quads(const struct paint *p, int32_t y, int32_t x, int32_t n,
			      const uint32_t *a)
{
	target_frags_cover(p->frags, y, x, n, a);
}

/* row4 of row y (cells at cover and area, its bits) to the paint's fragments, quad by quad. */
static void frags_row4(uint32_t *cover, uint32_t *area, uint64_t *bits, const struct paint *p,
		       int32_t y, int32_t x0, int32_t words, int32_t xend)
{
	blend_v4 acc = { 0 };
	int32_t next = 0;

	for (int32_t w = 0; w < words; w++) {
		for (uint64_t m = bits[w]; m; m &= m - 1) {
			int32_t c = (w * 64 + __builtin_ctzll(m)) * 4;
			int32_t stop = c < xend ? c : xend;
			uint32_t cov[4];
			blend_v4 a;

			if (stop > next && acc[0])
				frag_span(p, y, x0 + next, x0 + stop, acc[0]);
			a = quad_coverage(cover, area, c, &acc);
			memcpy(cov, &a, sizeof(cov));
			if (c < xend)
				frag_quads(p, y, x0 + c, xend - c < 4 ? xend - c : 4, cov);
			next = c + 4;
		}
		bits[w] = 0;
	}
}

/* band_sweep4's rows to the paint's fragments (frags_row4). */
static void frags_sweep4(const struct band_rows *b, const struct paint *p, int32_t n)
{
	for (int32_t r = 0; r < n; r++) {
		size_t c = (size_t)r * (size_t)b->stride;

		band_prefetch_row(p, b->y0 + r + PREFETCH_ROWS, b->x0, b->stride);
		frags_row4(b->cover + c, b->area + c, b->bits + (size_t)r * (size_t)b->words, p,
			   b->y0 + r, b->x0, b->words, b->xend);
	}
}

void band_sweep4(const struct band_rows *b, const struct paint *p, int32_t n)
{
	if (p->frags) {
		frags_sweep4(b, p, n);
		return;
	}
	for (int32_t r = 0; r < n; r++) {
		struct brow w = brow_of(b, p, r);

		band_prefetch_row(p, b->y0 + r + PREFETCH_ROWS, b->x0, b->stride);
		row4(&w, p, b->words, b->xend);
	}
}

#if defined(__x86_64__) || defined(__i386__)
/* quad_coverage of the eight cells c .. c + 7, acc in every lane. */
__attribute__((target("avx2"))) static inline __m256i oct_coverage(uint32_t *cover,
								    uint32_t *area, int32_t c,
								    __m256i *acc)
{
	const __m256i zero = _mm256_setzero_si256();
	__m256i x = _mm256_loadu_si256((const __m256i *)(cover + c));
	__m256i a = _mm256_loadu_si256((const __m256i *)(area + c)), v;

	_mm256_storeu_si256((__m256i *)(cover + c), zero);
	_mm256_storeu_si256((__m256i *)(area + c), zero);
	x = _mm256_add_epi32(x, _mm256_slli_si256(x, 4));
	x = _mm256_add_epi32(x, _mm256_slli_si256(x, 8));
	/* the low half's sum into every lane of the high half */
	x = _mm256_add_epi32(x, _mm256_permute2x128_si256(_mm256_shuffle_epi32(x, 0xff), x, 0x08));
	x = _mm256_add_epi32(x, *acc);
	*acc = _mm256_permutevar8x32_epi32(x, _mm256_set1_epi32(7));
	v = _mm256_sub_epi32(_mm256_slli_epi32(x, CELL_SHIFT + 1), a);
	v = _mm256_min_epi32(_mm256_abs_epi32(v), _mm256_set1_epi32((int32_t)FULL));
	v = _mm256_add_epi32(_mm256_sub_epi32(_mm256_slli_epi32(v, 8), v),
			     _mm256_set1_epi32((int32_t)(FULL / 2)));
	return _mm256_srai_epi32(v, 2 * CELL_SHIFT + 1);
}

/* blend_cover8 of the eight pixels at d: s at coverage a (lane i: pixel i's). */
__attribute__((target("avx2"))) static inline void oct_blend(uint32_t *d, __m256i a, blend_w8 s)
{
	blend_w8 v;

	memcpy(&v, d, sizeof(v));
	v = blend_cover8(v, (blend_w16)_mm256_or_si256(a, _mm256_slli_epi32(a, 16)), s);
	memcpy(d, &v, sizeof(v));
}

/*
 * A span's colour for its running sum run: the paint's at the coverage
 * of run (0 for 0), and the factor and colour of its eight-pixel blend.
 * Kept from span to span: the sum takes few values, the rows' windings.
 */
struct oct_colour {
	uint32_t run, c;
	blend_w16 ia;
	blend_w8 v8;
};

__attribute__((target("avx2"))) static inline struct oct_colour
oct_colour_of(const struct paint *p, uint32_t run)
{
	uint32_t c = blend_cover(p->color, cell_coverage(run << (CELL_SHIFT + 1), p->evenodd));

	return (struct oct_colour){ run, c, (blend_w16){ 0 } + (uint16_t)(255 - (c >> 24)),
				    (blend_w8){ 0 } + c };
}

/*
 * cell_span of the pixels x .. end - 1 of a SRC_OVER row onto pixels at
 * d, with the running sum run (k its colour once it is k's sum), the
 * same pixels: eight a step, the few past the last eight (where the clip
 * cuts the span) one by one, inline and free of calls, so that row8's
 * loop keeps its constants in vector registers (a call clobbers them).
 * Where the paint's colour is opaque (opaque, a constant), a span of it
 * goes to blend_fill instead, whose wmemset stores long runs faster than
 * this loop would; where the CPU has AVX-512 (avx512, a constant), a
 * translucent span of 16 pixels or more goes to blend_span16.
 */
__attribute__((target("avx2"), always_inline)) static inline void
oct_span(const struct paint *p, uint32_t *d, int32_t x, int32_t end, uint32_t run, bool opaque,
	 bool avx512, struct oct_colour *k)
{
	if (run != k->run)
		*k = oct_colour_of(p, run);

	const uint32_t c = k->c;
	const blend_w16 ia = k->ia;
	const blend_w8 v8 = k->v8;

	if (!c)
		return;
	if (opaque && c >> 24 == 255) {
		blend_fill(d + x, (size_t)(end - x), c);
		return;
	}
	if (avx512 && end - x >= 16) {
		blend_span16(d + x, end - x, c);
		return;
	}
	for (; x + 8 <= end; x += 8) {
		blend_w8 v;

		memcpy(&v, d + x, sizeof(v));
		v = blend_mul8(v, ia) + v8;
		memcpy(d + x, &v, sizeof(v));
	}
	for (; x < end; x++)
		blend_pixel(d + x, c);
}

/* Where a band's scratch holds its spans, the first pair of each row and the pairs. */
struct pair_lists {
	struct band_span *spans;
	int32_t *first;
	uint16_t *pairs;
};

static struct pair_lists pair_lists_of(const struct band_rows *b, int32_t n)
{
	struct pair_lists l;

	l.spans = b->scratch;
	l.first = (int32_t *)(l.spans + b->stride / 8 + 1);
	l.pairs = (uint16_t *)(l.first + n + 1);
	return l;
}

#define VBMI2 "avx512f,avx512bw,avx512vbmi2,bmi2"

/*
 * Lists the touched pairs of rows 0 .. n - 1 of b, each by its first
 * cell / 8, in x order, 32 pairs a vpcompressw, and zeroes their bits
 * (where the CPU has AVX-512 VBMI2: a loop over the bits, pair by pair,
 * costs more than row8_listed saves).
 */
__attribute__((target(VBMI2))) static void band_pairs_vbmi2(const struct band_rows *b, int32_t n)
{
	const __m512i lane = _mm512_set_epi16(31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19,
					      18, 17, 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5,
					      4, 3, 2, 1, 0);
	struct pair_lists l = pair_lists_of(b, n);
	uint64_t *bits = b->bits;
	int32_t k = 0;

	for (int32_t r = 0; r < n; r++) {
		l.first[r] = k;
		for (int32_t w = 0; w < b->words; w++, bits++) {
			/* bit i of pairs: pair w * 32 + i touched (by halves, for 32-bit x86 too) */
			uint64_t m = *bits | *bits >> 1;
			uint32_t pairs = _pext_u32((uint32_t)m, 0x55555555u) |
					 _pext_u32((uint32_t)(m >> 32), 0x55555555u) << 16;
			__m512i id = _mm512_add_epi16(lane, _mm512_set1_epi16((int16_t)(w * 32)));

			_mm512_storeu_si512(l.pairs + k, _mm512_maskz_compress_epi16(pairs, id));
			k += __builtin_popcount(pairs);
			*bits = 0;
		}
	}
	l.first[n] = k;
}

/*
 * row4 of a SRC_OVER row onto pixels, eight cells a step: the row's
 * cells at cover and area, its bits, its pixels at dst, s the colour,
 * opaque whether it is and avx512 whether the CPU has AVX-512 (constants,
 * for oct_span), k the colour of the last span's sum. The pair the clip
 * cuts is blended after the loop, its pixels left of the clip one by one,
 * so that the loop makes no calls but blend_fill's and blend_span16's.
 */
__attribute__((target("avx2"), always_inline)) static inline void
row8(uint32_t *cover, uint32_t *area, uint64_t *bits, uint32_t *dst, const struct paint *p,
     blend_w8 s, int32_t words, int32_t xend, bool opaque, bool avx512, struct oct_colour *k)
{
	__m256i acc = _mm256_setzero_si256(), cut_a = acc;
	int32_t next = 0, cut = -1;

	for (int32_t w = 0; w < words; w++) {
		for (uint64_t m = bits[w]; m;) {
			int32_t b = __builtin_ctzll(m) & ~1, c = (w * 64 + b) * 4;
			int32_t stop = c < xend ? c : xend;
			uint32_t run = (uint32_t)_mm256_cvtsi256_si32(acc);
			__m256i a;

			m &= ~(3ull << b);
			if (stop > next && run)
				oct_span(p, dst, next, stop, run, opaque, avx512, k);
			a = oct_coverage(cover, area, c, &acc);
			if (c + 8 <= xend)
				oct_blend(dst + c, a, s);
			else if (c < xend)
				cut = c, cut_a = a;
			next = c + 8;
		}
		bits[w] = 0;
	}
	if (cut >= 0) {
		quad_pixels(p, dst, NULL, cut, (blend_v4)_mm256_castsi256_si128(cut_a), xend);
		quad_pixels(p, dst, NULL, cut + 4, (blend_v4)_mm256_extracti128_si256(cut_a, 1), xend);
	}
}

#define LISTED VBMI2 ",avx2"

/*
 * oct_blend of the eight pixels at d0 and the eight at d1 (apart) at
 * coverages a0 and a1, in one AVX-512 step: the same pixels.
 */
__attribute__((target(LISTED), always_inline)) static inline void
oct_blend2(uint32_t *d0, uint32_t *d1, __m256i a0, __m256i a1, blend_z16 s)
{
	const __m512i alpha = _mm512_broadcast_i32x4(
		_mm_setr_epi8(3, -1, 3, -1, 7, -1, 7, -1, 11, -1, 11, -1, 15, -1, 15, -1));
	__m512i a = _mm512_inserti64x4(_mm512_castsi256_si512(a0), a1, 1);
	__m512i d = _mm512_inserti64x4(
		_mm512_castsi256_si512(_mm256_loadu_si256((const __m256i *)d0)),
		_mm256_loadu_si256((const __m256i *)d1), 1);
	blend_z16 c, v;
	blend_z32 ia;

	a = _mm512_or_si512(a, _mm512_slli_epi32(a, 16));
	c = blend_mul16(s, (blend_z32)a);
	ia = 255 - (blend_z32)_mm512_shuffle_epi8((__m512i)c, alpha);
	v = c + blend_mul16((blend_z16)d, ia);
	_mm256_storeu_si256((__m256i *)d0, _mm512_castsi512_si256((__m512i)v));
	_mm256_storeu_si256((__m256i *)d1, _mm512_extracti64x4_epi64((__m512i)v, 1));
}

/*
 * One touched pair of row8_listed at cell c: the span before it listed
 * at spans + *nspans (kept when it has pixels and is inside), its
 * coverages into *a, acc and *next stepped past it.
 */
__attribute__((target(LISTED), always_inline)) static inline void
listed_pair(uint32_t *cover, uint32_t *area, int32_t c, int32_t xend, struct band_span *spans,
	    int32_t *nspans, int32_t *next, __m256i *acc, __m256i *a)
{
	int32_t stop = c < xend ? c : xend;
	uint32_t run = (uint32_t)_mm256_cvtsi256_si32(*acc);

	spans[*nspans] = (struct band_span){ *next, stop, run };
	*nspans += (stop > *next) & (run != 0);
	*a = oct_coverage(cover, area, c, acc);
	*next = c + 8;
}

/*
 * A pair of row8_listed at cell c, coverages a, that is not blended with
 * another: blended, or kept as the pair the clip cuts.
 */
__attribute__((target(LISTED), always_inline)) static inline void
listed_one(uint32_t *dst, int32_t c, __m256i a, blend_w8 s, int32_t xend, int32_t *cut,
	   __m256i *cut_a)
{
	if (c + 8 <= xend)
		oct_blend(dst + c, a, s);
	else if (c < xend)
		*cut = c, *cut_a = a;
}

/*
 * oct_span of row8_listed, but that a span of 16 pixels or more goes
 * sixteen pixels an AVX-512 step inline, in place of a call (measured
 * faster here): of an opaque colour stored, the last sixteen
 * overlapping, else blended by blend_span16_inline.
 */
__attribute__((target(LISTED), always_inline)) static inline void
listed_span(const struct paint *p, uint32_t *d, int32_t x, int32_t end, uint32_t run,
	    bool opaque, struct oct_colour *k)
{
	if (run != k->run)
		*k = oct_colour_of(p, run);
	if (k->c && end - x >= 16 && !opaque) {
		blend_span16_inline(d + x, end - x, k->c);
		return;
	}
	if (k->c >> 24 == 255 && end - x >= 16 && opaque) {
		const __m512i v = _mm512_set1_epi32((int)k->c);

		for (; x + 16 <= end; x += 16)
			_mm512_storeu_si512(d + x, v);
		_mm512_storeu_si512(d + end - 16, v);
		return;
	}
	oct_span(p, d, x, end, run, opaque, !opaque, k);
}

/*
 * row8 over the row's touched pairs as band_pairs_vbmi2 lists them
 * (npairs at pairs), the same pixels: the pairs two at a time, blended
 * in one AVX-512 step, and the span before each listed at spans, so that
 * the pass has no branch that the cells decide; the spans are filled
 * after it, their pixels apart from the pairs'. The pair the clip cuts
 * is blended last, its pixels left of the clip one by one.
 */
__attribute__((target(LISTED), always_inline)) static inline void
row8_listed(uint32_t *cover, uint32_t *area, const uint16_t *pairs, int32_t npairs,
	    struct band_span *spans, uint32_t *dst, const struct paint *p, blend_w8 s,
	    blend_z16 s16, int32_t xend, bool opaque, struct oct_colour *k)
{
	__m256i acc = _mm256_setzero_si256(), cut_a = acc, a0, a1;
	int32_t next = 0, cut = -1, nspans = 0, i = 0;

	for (; i + 2 <= npairs; i += 2) {
		int32_t c0 = pairs[i] * 8, c1 = pairs[i + 1] * 8;

		listed_pair(cover, area, c0, xend, spans, &nspans, &next, &acc, &a0);
		listed_pair(cover, area, c1, xend, spans, &nspans, &next, &acc, &a1);
		if (c1 + 8 <= xend) {
			oct_blend2(dst + c0, dst + c1, a0, a1, s16);
		} else {
			listed_one(dst, c0, a0, s, xend, &cut, &cut_a);
			listed_one(dst, c1, a1, s, xend, &cut, &cut_a);
		}
	}
	if (i < npairs) {
		listed_pair(cover, area, pairs[i] * 8, xend, spans, &nspans, &next, &acc, &a0);
		listed_one(dst, pairs[i] * 8, a0, s, xend, &cut, &cut_a);
	}
	for (int32_t j = 0; j < nspans; j++)
		listed_span(p, dst, spans[j].x, spans[j].end, spans[j].run, opaque, k);
	if (cut >= 0) {
		quad_pixels(p, dst, NULL, cut, (blend_v4)_mm256_castsi256_si128(cut_a), xend);
		quad_pixels(p, dst, NULL, cut + 4, (blend_v4)_mm256_extracti128_si256(cut_a, 1), xend);
	}
}

/* rows8 by row8_listed, after band_pairs_vbmi2 has listed the rows' pairs. */
__attribute__((target(LISTED), always_inline)) static inline void
rows8_listed(const struct band_rows *b, const struct paint *p, int32_t n, bool opaque)
{
	const blend_w8 s = (blend_w8){ 0 } + p->color;
	const blend_z16 s16 = (blend_z16){ 0 } + p->color;
	const ptrdiff_t stride = b->stride, pitch = p->s->stride;
	uint32_t *cover = b->cover, *area = b->area, *dst = paint_row(p, b->y0) + b->x0;
	struct oct_colour k = oct_colour_of(p, 0);
	struct pair_lists l = pair_lists_of(b, n);

	band_pairs_vbmi2(b, n);
	for (int32_t r = 0; r < n; r++) {
		band_prefetch_row(p, b->y0 + r + PREFETCH_ROWS, b->x0, (int32_t)stride);
		row8_listed(cover, area, l.pairs + l.first[r], l.first[r + 1] - l.first[r],
			    l.spans, dst, p, s, s16, b->xend, opaque, &k);
		cover += stride;
		area += stride;
		dst += pitch;
	}
}

/* rows8_listed of an opaque colour apart from the others, as band_sweep8. */
__attribute__((target(LISTED))) static void band_sweep8_listed(const struct band_rows *b,
								 const struct paint *p, int32_t n)
{
	if (p->color >> 24 == 255)
		rows8_listed(b, p, n, true);
	else
		rows8_listed(b, p, n, false);
}

/* band_sweep4's rows by row8, stepping from row to row. */
__attribute__((target("avx2"), always_inline)) static inline void
rows8(const struct band_rows *b, const struct paint *p, int32_t n, bool opaque, bool avx512)
{
	const blend_w8 s = (blend_w8){ 0 } + p->color;
	const ptrdiff_t stride = b->stride, words = b->words, pitch = p->s->stride;
	uint32_t *cover = b->cover, *area = b->area, *dst = paint_row(p, b->y0) + b->x0;
	uint64_t *bits = b->bits;
	struct oct_colour k = oct_colour_of(p, 0);

	for (int32_t r = 0; r < n; r++) {
		band_prefetch_row(p, b->y0 + r + PREFETCH_ROWS, b->x0, (int32_t)stride);
		row8(cover, area, bits, dst, p, s, (int32_t)words, b->xend, opaque, avx512, &k);
		cover += stride;
		area += stride;
		bits += words;
		dst += pitch;
	}
}

/*
 * rows8 of an opaque colour apart from the others: only they take
 * blend_fill's call, and only translucent ones blend_span16's, where the
 * CPU has AVX-512 (asked once a band); band_sweep8_listed where it has
 * AVX-512 VBMI2.
 */
__attribute__((target("avx2"))) static void band_sweep8(const struct band_rows *b,
							 const struct paint *p, int32_t n)
{
	if (__builtin_cpu_supports("avx512vbmi2") && __builtin_cpu_supports("bmi2"))
		band_sweep8_listed(b, p, n);
	else if (p->color >> 24 == 255)
		rows8(b, p, n, true, false);
	else if (__builtin_cpu_supports("avx512bw"))
		rows8(b, p, n, false, true);
	else
		rows8(b, p, n, false, false);
}

/*
 * The pair of quads at cell c, coverages a, under an operator but
 * SRC_OVER: blended at once by blend_any_oct, or where the clip cuts the
 * pair, its pixels left of the clip by quad_pixels.
 */
__attribute__((target("avx2"), always_inline)) static inline void
pair_any(const struct brow *r, const struct paint *p, int32_t c, __m256i a, int32_t xend)
{
	blend_v4 lo = (blend_v4)_mm256_castsi256_si128(a);
	blend_v4 hi = (blend_v4)_mm256_extracti128_si256(a, 1);

	if (c + 8 <= xend) {
		blend_any_oct(r->dst + c, lo, hi, p->color, p->op);
	} else if (c < xend) {
		quad_pixels(p, r->dst, NULL, c, lo, xend);
		quad_pixels(p, r->dst, NULL, c + 4, hi, xend);
	}
}

/*
 * row4 of a row onto pixels under an operator but SRC_OVER, eight cells a
 * step: each aligned pair of quads with one touched blended at once by
 * blend_any_oct, one call a pair (where the clip cuts the pair, its pixels
 * left of the clip by quad_pixels), the spans between as row4 has them.
 */
__attribute__((target("avx2"))) static void row_any8(const struct brow *r, const struct paint *p,
						      int32_t words, int32_t xend)
{
	__m256i acc = _mm256_setzero_si256();
	int32_t next = 0;

	for (int32_t w = 0; w < words; w++) {
		for (uint64_t m = r->bits[w]; m;) {
			int32_t b = __builtin_ctzll(m) & ~1, c = (w * 64 + b) * 4;
			int32_t stop = c < xend ? c : xend;
			uint32_t run = (uint32_t)_mm256_cvtsi256_si32(acc);
			__m256i a;

			m &= ~(3ull << b);
			if (stop > next && run)
				cell_span(p, r->dst, NULL, next, stop - next, run);
			a = oct_coverage(r->cover, r->area, c, &acc);
			pair_any(r, p, c, a, xend);
			next = c + 8;
		}
		r->bits[w] = 0;
	}
}

/*
 * row_any8 over the row's touched pairs as band_pairs_vbmi2 lists them
 * (npairs at pairs), the same pixels: the spans between them listed at
 * spans in the pass over the pairs (free of branches that the cells
 * decide, as row8_listed's), and filled after it, their pixels apart.
 */
__attribute__((target(LISTED), always_inline)) static inline void
row_any8_listed(const struct brow *r, const struct paint *p, const uint16_t *pairs,
		int32_t npairs, struct band_span *spans, int32_t xend)
{
	__m256i acc = _mm256_setzero_si256(), a;
	int32_t next = 0, nspans = 0;

	for (int32_t i = 0; i < npairs; i++) {
		int32_t c = pairs[i] * 8;

		listed_pair(r->cover, r->area, c, xend, spans, &nspans, &next, &acc, &a);
		pair_any(r, p, c, a, xend);
	}
	for (int32_t j = 0; j < nspans; j++)
		cell_span(p, r->dst, NULL, spans[j].x, spans[j].end - spans[j].x, spans[j].run);
}

/* band_sweep_any8 by row_any8_listed, after band_pairs_vbmi2 has listed the rows' pairs. */
__attribute__((target(LISTED))) static void band_sweep_any8_listed(const struct band_rows *b,
								     const struct paint *p,
								     int32_t n)
{
	struct pair_lists l = pair_lists_of(b, n);

	band_pairs_vbmi2(b, n);
	for (int32_t r = 0; r < n; r++) {
		struct brow w = brow_of(b, p, r);

		band_prefetch_row(p, b->y0 + r + PREFETCH_ROWS, b->x0, b->stride);
		row_any8_listed(&w, p, l.pairs + l.first[r], l.first[r + 1] - l.first[r], l.spans,
				b->xend);
	}
}

/*
 * band_sweep4's rows onto pixels under an operator but SRC_OVER by
 * row_any8; by band_sweep_any8_listed where the CPU has AVX-512 VBMI2.
 */
__attribute__((target("avx2"))) static void band_sweep_any8(const struct band_rows *b,
							     const struct paint *p, int32_t n)
{
	if (__builtin_cpu_supports("avx512vbmi2") && __builtin_cpu_supports("bmi2")) {
		band_sweep_any8_listed(b, p, n);
		return;
	}
	for (int32_t r = 0; r < n; r++) {
		struct brow w = brow_of(b, p, r);

		band_prefetch_row(p, b->y0 + r + PREFETCH_ROWS, b->x0, b->stride);
		row_any8(&w, p, b->words, b->xend);
	}
}

/*
 * frags_row4 eight cells a step: each aligned pair of quads with one
 * touched, its eight coverages in one target_frags_cover (those left of
 * the clip), the spans between as frags_row4 has them.
 */
__attribute__((target("avx2"))) static void frags_row8(uint32_t *cover, uint32_t *area,
							uint64_t *bits, const struct paint *p,
							int32_t y, int32_t x0, int32_t words,
							int32_t xend)
{
	__m256i acc = _mm256_setzero_si256();
	int32_t next = 0;

	for (int32_t w = 0; w < words; w++) {
		for (uint64_t m = bits[w]; m;) {
			int32_t b = __builtin_ctzll(m) & ~1, c = (w * 64 + b) * 4;
			int32_t stop = c < xend ? c : xend;
			uint32_t run = (uint32_t)_mm256_cvtsi256_si32(acc), a[8];

			m &= ~(3ull << b);
			if (stop > next && run)
				frag_span(p, y, x0 + next, x0 + stop, run);
			_mm256_storeu_si256((__m256i *)a, oct_coverage(cover, area, c, &acc));
			if (c < xend)
				frag_quads(p, y, x0 + c, xend - c < 8 ? xend - c : 8, a);
			next = c + 8;
		}
		bits[w] = 0;
	}
}

/* band_sweep4's rows to the paint's fragments by frags_row8. */
__attribute__((target("avx2"))) static void frags_sweep8(const struct band_rows *b,
							  const struct paint *p, int32_t n)
{
	for (int32_t r = 0; r < n; r++) {
		size_t c = (size_t)r * (size_t)b->stride;

		band_prefetch_row(p, b->y0 + r + PREFETCH_ROWS, b->x0, b->stride);
		frags_row8(b->cover + c, b->area + c, b->bits + (size_t)r * (size_t)b->words, p,
			   b->y0 + r, b->x0, b->words, b->xend);
	}
}

void band_sweep(const struct band_rows *b, const struct paint *p, int32_t n)
{
	bool wide = !p->a8 && __builtin_cpu_supports("avx2");

	if (wide && p->frags)
		frags_sweep8(b, p, n);
	else if (wide && p->op == RASTER_BLEND_SRC_OVER)
		band_sweep8(b, p, n);
	else if (wide && blend_oct_op(p->op))
		band_sweep_any8(b, p, n);
	else
		band_sweep4(b, p, n);
}
#else
void band_sweep(const struct band_rows *b, const struct paint *p, int32_t n)
{
	band_sweep4(b, p, n);
}
#endif
