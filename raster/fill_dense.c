/* SPDX-License-Identifier: MIT */
/*
 * A small shape's A8 coverage by a dense accumulator over its whole box:
 * the pixels fill_exact stores into a mask, bit for bit, for the shapes
 * whose every cell fill_exact would sum (the rest left to it).
 *
 * Each edge walks its rows exactly as fill_exact.c's edge_row and
 * add_piece do (the same x at each row boundary, the same heights at each
 * cell boundary, the same integers), but instead of a cell's cover and
 * area it adds cover * 2 CELL_ONE - area to the cell and area to the one
 * right of it: the running sum of a row is then, at each cell, fill_exact's
 * (covers up to and with it) * 2 CELL_ONE - its area, modulo 2^32 as there,
 * and between cells the running sum of covers alone. One pass a row turns
 * the sums into bytes (cell_coverage) and zeroes them, so the accumulator
 * (ctx->cells, kept all zero) needs no clearing and no pixel is visited
 * twice; the mask needs no clearing either.
 *
 * fill_exact sums a cell's cover and area unless the cell is complex (its
 * edges not one run that fill_exact.c vouches for, resolved exactly by
 * fill_overlap.c from unrounded pieces) or the ring is convex (each pixel
 * in closed form by fill_exact_convex.c). So this fill refuses (returns 1)
 * a single ring that turns one way only, or does once its runs along the
 * clip's top or bottom are set aside (the two ways fill_exact may find it
 * convex: maybe_convex). It keeps, per cell, the
 * edges that reached it as an interval of consecutive edges of one contour
 * (stamped with ids that grow from call to call, so that the stamps need
 * no clearing), and lists the cells whose edges are not such an interval
 * of at most RUN_GAP + 2 edges that is two edges not folding back, or, in
 * a contour of at least 2 (RUN_GAP + 2) + 2 edges, runs one way in y
 * without a horizontal edge or is an arc within 180 degrees. fill_exact's
 * run of an unlisted cell, in whatever order its edges arrive, stays one:
 * each joins within RUN_GAP + 1 edges by the near way round, over steps
 * that keep the graph or the arc, so none is complex there. The listed
 * cells are tagged again afterwards as fill_exact tags them (retag), and
 * take fill_overlap.c's coverage where it finds them complex. A single
 * ring with listed cells needs fill_exact's choice of its sweep: without
 * tags when it finds the ring simple, which is told here when the ring is
 * star-shaped (simple) or has too many points to be tested (not), and
 * refused otherwise.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fill.h"
#include "fill_band.h"
#include "fill_run.h"

/* Runs of at most MAX_RUN edges are vouched for, in contours of at least MIN_CONTOUR. */
#define MAX_RUN (RUN_GAP + 2)
#define MIN_CONTOUR (2 * MAX_RUN + 2)
/* The most cells whose tags are made again as fill_exact makes them. */
#define MAX_FLAGGED 4096u

/*
 * An edge as run_join sees it, and the steps in a row up to it that keep
 * a graph (at most MAX_RUN - 1; none before its contour's first). The
 * cells listed as fill_exact might find them complex are tagged again
 * exactly as fill_exact.c tags them: each row's edges in the order of its
 * active edge list (by first row, then id), each cell's run grown by the
 * same run_join (fill_run.h), on the same edge ids; a complex cell then
 * takes fill_overlap.c's coverage from the same row pieces.
 */
struct tedge {
	struct run_edge run;
	uint32_t graph;
};

static inline struct run_edges tedge_runs(const struct tedge *e)
{
	return (struct run_edges){ (const char *)&e->run, sizeof *e };
}

/*
 * The edges of the contour of cnt points at v as run_join sees them, ids
 * first .. first + cnt - 1, into e (fill_exact.c's build_edges), and their
 * steps that keep a graph.
 */
static void contour_edges(const struct fix_point *v, uint32_t cnt, uint32_t first, struct tedge *e)
{
	for (uint32_t i = 0; i < cnt; i++) {
		struct fix_point a = v[i], b = v[i + 1 < cnt ? i + 1 : 0];

		e[i] = (struct tedge){ .run = { .id = first + i, .ring = first, .vx = b.x - a.x,
						.vy = b.y - a.y } };
	}
	e[0].run.wrap = first + cnt - 1;
	e[cnt - 1].run.wrap = first;
	for (uint32_t i = 0; i < cnt; i++) {
		run_step_into(&e[i ? i - 1 : cnt - 1].run, &e[i].run);
		e[i].graph = (e[i].run.into_flags & RUN_NOT_GRAPH) || !i ? 0
			     : e[i - 1].graph < MAX_RUN - 1 ? e[i - 1].graph + 1 : MAX_RUN - 1;
	}
}

/* The edges that reached a cell: ids lo .. hi of one contour, round its end. */
struct stamp {
	uint32_t lo, hi;
};

/* An edge top to bottom, x relative to the grid's left, and its walk (fill_exact.c's cedge). */
struct dedge {
	int32_t x0, y0, x1, y1, dir, dy;
	int32_t x;		/* x where the current row's piece starts */
	int64_t q, rem, lift, mod;	/* |x - x0| at the next row boundary, and its step */
};

/* The accumulator and stamps of a shape, and the contour whose edges walk now. */
struct dense {
	uint32_t *acc;
	struct stamp *st;
	int32_t stride;		/* accumulator cells a row */
	int32_t pitch;		/* stamps a row: the grid's cells */
	uint32_t base;		/* ids up to base are earlier calls' */
	uint32_t first, n;	/* the contour's first id and its edges */
	const struct tedge *steps;	/* the contour's edges, by id - first */
	uint32_t *flagged;	/* cells (stamp indices) fill_exact might find complex */
	uint32_t nflagged;
	bool bad;		/* more of them than MAX_FLAGGED */
};

/* (a - b) modulo n, for a, b in 0 .. n - 1. */
static uint32_t mod_sub(uint32_t a, uint32_t b, uint32_t n)
{
	return a >= b ? a - b : a + n - b;
}

/* The side a cross product turns to: 1, -1 or 0. */
static int sign(int64_t v)
{
	return (v > 0) - (v < 0);
}


/*
 * Whether the interval of k edges (2 <= k <= MAX_RUN) from position lo of
 * the contour is a run fill_exact keeps whatever the order its edges
 * arrive in: two edges not folding back; or, in a contour long enough
 * that the near way round is through the interval, a graph (every step
 * one way in y, none horizontal), or an arc whose turns all go one way
 * and whose directions stay within 180 degrees of its first (then so do
 * those of every part of it, which is what fill_exact checks as it grows).
 */
static bool run_ok(const struct dense *d, uint32_t lo, uint32_t k)
{
	const struct tedge *e = d->steps, *first = &e[lo];
	bool graph = true, arc = true;
	int turn = 0;

	if (k == 2)
		return !(e[(lo + 1) % d->n].run.into_flags & RUN_NOT_ARC);
	if (d->n < MIN_CONTOUR)
		return false;
	for (uint32_t i = 1; i < k && (graph || arc); i++) {
		const struct tedge *b = &e[(lo + i) % d->n], *a = &e[(lo + i - 1) % d->n];
		int s = sign(run_cross(&a->run, &b->run));

		graph = graph && !(b->run.into_flags & RUN_NOT_GRAPH);
		if ((b->run.into_flags & RUN_NOT_ARC) || (s && turn && s != turn))
			arc = false;
		turn = s ? s : turn;
		if (turn && sign(run_cross(&first->run, &b->run)) != turn)
			arc = false;
	}
	return graph || arc;
}

/* Edge id joins the cell's interval s, when it is one of its contour; false if it cannot. */
static bool join(const struct dense *d, struct stamp *s, uint32_t id)
{
	uint32_t n = d->n, lo, hi, at, len, past, before;

	if (s->lo < d->first || s->lo - d->first >= n)
		return false;	/* another contour's */
	lo = s->lo - d->first, hi = s->hi - d->first, at = id - d->first;
	len = mod_sub(hi, lo, n) + 1;
	if (mod_sub(at, lo, n) < len)
		return true;
	past = mod_sub(at, hi, n), before = mod_sub(lo, at, n);
	if (past <= before) {
		if (len + past > MAX_RUN || !run_ok(d, lo, len + past))
			return false;
		s->hi = id;
	} else {
		if (len + before > MAX_RUN || !run_ok(d, at, len + before))
			return false;
		s->lo = id;
	}
	return true;
}

/*
 * Edge id (of the contour walking now) reaches cell c of the row at st; a
 * cell it cannot vouch for is listed once (its stamp's lo 0 from then on).
 */
static inline __attribute__((always_inline)) void touch(struct dense *d, struct stamp *st, int32_t c, uint32_t id)
{
	struct stamp *s = &st[c];

	if (s->hi <= d->base) {
		s->lo = s->hi = id;
	} else if (s->hi + 1 == id && id != d->first && s->lo <= s->hi && d->n >= MIN_CONTOUR &&
		   id - s->lo <= d->steps[id - d->first].graph) {
		s->hi = id;	/* the next edge, the steps up to it a graph: the usual case */
	} else if (!s->lo) {
		s->hi = id;
	} else if (!join(d, s, id)) {
		if (d->nflagged < MAX_FLAGGED)
			d->flagged[d->nflagged++] = (uint32_t)(s - d->st);
		else
			d->bad = true;
		s->lo = 0, s->hi = id;
	}
}

/* fill_exact.c's cell_add, into the accumulator's row at acc and the stamps' at st. */
static inline __attribute__((always_inline)) void cell_add(struct dense *d, uint32_t *acc, struct stamp *st, int32_t c,
			    int32_t cover, int32_t area, uint32_t id)
{
	acc[c] += ((uint32_t)cover << (CELL_SHIFT + 1)) - (uint32_t)area;
	acc[c + 1] += (uint32_t)area;
	touch(d, st, c, id);
}

/* fill_exact.c's add_middle: the whole cells c0 .. c1 - 1 of a piece, from height y up to c0. */
static int32_t add_middle(struct dense *d, uint32_t *acc, struct stamp *st, const struct dedge *e,
			  int32_t c0, int32_t c1, int32_t y, int32_t rem, int32_t h, int32_t dx,
			  uint32_t id)
{
	int32_t lift = (h << CELL_SHIFT) / dx, mod = (h << CELL_SHIFT) % dx;
	int32_t dir = e->dir, prev = y;

	for (int32_t c = c0; c < c1; c++) {
		int32_t carry;

		rem += mod;
		carry = rem >= dx;
		rem -= dx & -carry;
		y += lift + carry;
		cell_add(d, acc, st, c, dir * (y - prev), dir * (y - prev) * CELL_ONE, id);
		prev = y;
	}
	return y;
}

/* fill_exact.c's add_piece: the piece from xa to xb, h > 0 high, split at cell boundaries. */
static inline __attribute__((always_inline)) void add_piece(struct dense *d, uint32_t *acc, struct stamp *st, const struct dedge *e,
		      int32_t xa, int32_t xb, int32_t h, uint32_t id)
{
	int32_t xl = xa < xb ? xa : xb, xr = xa < xb ? xb : xa;
	int32_t c0 = xl >> CELL_SHIFT, c1 = (xr - 1) >> CELL_SHIFT;
	int32_t dir = e->dir, dh = dir * h;

	if (c1 <= c0) {
		cell_add(d, acc, st, c0, dh, dh * (xl + xr - 2 * (c0 << CELL_SHIFT)), id);
		return;
	}

	int32_t dx = xr - xl;
	int32_t num = h * (((c0 + 1) << CELL_SHIFT) - xl) + dx / 2;
	int32_t y = num / dx;

	cell_add(d, acc, st, c0, dir * y, dir * y * ((xl & (CELL_ONE - 1)) + CELL_ONE), id);
	if (c1 > c0 + 1)
		y = add_middle(d, acc, st, e, c0 + 1, c1, y, num % dx, h, dx, id);
	cell_add(d, acc, st, c1, dir * (h - y), dir * (h - y) * (xr - (c1 << CELL_SHIFT)), id);
}

/*
 * fill_exact.c's edge_start for an edge of a ring (its top y0) crossing a
 * row boundary: |x - x0| at the first one, and its step.
 */
static void edge_start(struct dedge *e, int64_t adx)
{
	int32_t dy = e->dy;
	int64_t num = adx * ((e->y0 | (CELL_ONE - 1)) + 1 - e->y0) + dy / 2;

	e->q = num / dy;
	e->rem = num % dy;
	e->lift = (adx << CELL_SHIFT) / dy;
	e->mod = (adx << CELL_SHIFT) % dy;
}

/* Every row of edge e (not horizontal) from row0 of the grid on, as fill_exact.c's edge_row. */
static void edge_rows(struct dense *d, struct dedge *e, int32_t row0, uint32_t id)
{
	int32_t y = e->y0 >> CELL_SHIFT, last = (e->y1 - 1) >> CELL_SHIFT;
	uint32_t *acc = d->acc + (size_t)(y - row0) * (size_t)d->stride;
	struct stamp *st = d->st + (size_t)(y - row0) * (size_t)d->pitch;

	for (; y <= last; y++, acc += d->stride, st += d->pitch) {
		int32_t top = y << CELL_SHIFT;
		int32_t ys = e->y0 > top ? e->y0 : top;
		int32_t ye = e->y1 < top + CELL_ONE ? e->y1 : top + CELL_ONE;
		int32_t xb = ye == e->y1 ? e->x1 : e->x0 + (int32_t)(e->x1 > e->x0 ? e->q : -e->q);
		int64_t rem = e->rem + e->mod, carry = rem >= e->dy;

		add_piece(d, acc, st, e, e->x, xb, ye - ys, id);
		e->x = xb;
		e->rem = rem - (e->dy & -carry);
		e->q += e->lift + carry;
	}
}

/* A horizontal edge's cells, stamped as fill_exact.c's edge_flat tags them. */
static void edge_flat(struct dense *d, const struct dedge *e, int32_t row0, uint32_t id)
{
	int32_t xl = e->x0 < e->x1 ? e->x0 : e->x1, xr = e->x0 < e->x1 ? e->x1 : e->x0;
	struct stamp *st;

	if (!(e->y0 & (CELL_ONE - 1)))
		return;
	st = d->st + (size_t)((e->y0 >> CELL_SHIFT) - row0) * (size_t)d->pitch;
	for (int32_t c = xl >> CELL_SHIFT; c <= (xr - 1) >> CELL_SHIFT; c++)
		touch(d, st, c, id);
}

/* Edge i of the ring of n points at v, top to bottom, relative to the grid's left ox. */
static inline __attribute__((always_inline)) struct dedge edge_of(const struct fix_point *v, uint32_t n, uint32_t i, int32_t ox)
{
	struct fix_point a = v[i], b = v[i + 1 < n ? i + 1 : 0];
	int32_t dir = a.y < b.y ? 1 : -1;
	struct dedge e;

	if (dir < 0) {
		struct fix_point t = a;

		a = b, b = t;
	}
	e.x0 = a.x - ox, e.y0 = a.y, e.x1 = b.x - ox, e.y1 = b.y;
	e.dir = dir, e.dy = b.y - a.y;
	e.x = e.x0;
	e.q = e.rem = e.lift = e.mod = 0;	/* an edge within a row has no boundary to cross */
	if (e.dy && a.y >> CELL_SHIFT != (b.y - 1) >> CELL_SHIFT)
		edge_start(&e, (int64_t)(b.x > a.x ? b.x - a.x : a.x - b.x));
	return e;
}


/* Whether the ring of n points at v (kept, when not NULL, drops them) turns one way only. */
static bool turns_one_way(const struct fix_point *v, uint32_t n, const bool *dropped)
{
	int turn = 0;

	for (uint32_t i = 0, k = 0; i < n; i++) {
		struct fix_point a, b, c;
		uint32_t j;

		if (dropped && dropped[i])
			continue;
		for (j = (i + 1) % n; dropped && dropped[j]; j = (j + 1) % n)
			;
		for (k = (j + 1) % n; dropped && dropped[k]; k = (k + 1) % n)
			;
		a = v[i], b = v[j], c = v[k];

		int s = sign((int64_t)(b.x - a.x) * (c.y - b.y) - (int64_t)(b.y - a.y) * (c.x - b.x));

		if (s && turn && s != turn)
			return false;
		turn = s ? s : turn;
	}
	return true;
}

/*
 * Whether fill_exact might fill the rings in closed form: one ring whose
 * turns all go one way (every convex ring's), or, where its box is on the
 * top or bottom of the clip, whose points but those inside runs along
 * those sides do (fill_exact.c's ring_kept, straightened before its test).
 * dropped: room for a flag a point.
 */
static bool maybe_convex(const struct rings *rg, bool *dropped)
{
	const struct fix_point *v = rg->pts;
	int32_t top = rg->box.y0 * (1 << rg->shift), bottom = rg->box.y1 * (1 << rg->shift);
	uint32_t n = rg->npts, kept = 0;

	if (rg->ncontours != 1)
		return false;
	if (turns_one_way(v, n, NULL))
		return true;
	if (rg->min.y != top && rg->max.y != bottom)
		return false;
	for (uint32_t i = 0; i < n; i++) {
		int32_t y = v[i].y;

		dropped[i] = (y == top || y == bottom) && v[i ? i - 1 : n - 1].y == y &&
			     v[i + 1 < n ? i + 1 : 0].y == y;
		kept += !dropped[i];
	}
	return kept >= 3 && turns_one_way(v, n, dropped);
}

/*
 * Cells c .. n - 1 of a row of the accumulator, whose running sum before c
 * is sum, as coverage bytes at m, zeroed as they are read.
 */
static void sweep_cells(uint32_t *acc, uint8_t *m, int32_t c, int32_t n, uint32_t sum,
			bool evenodd)
{
	for (; c < n; c++) {
		sum += acc[c];
		acc[c] = 0;
		m[c] = (uint8_t)cell_coverage(sum, evenodd);
	}
}

#if defined(__x86_64__)
#include <immintrin.h>

/* cell_coverage of eight running sums (|INT32_MIN| is 2^31 as in cell_coverage). */
__attribute__((target("avx2"))) static inline __m256i coverage8(__m256i v, bool evenodd)
{
	const __m256i full = _mm256_set1_epi32((int)FULL);
	__m256i a = _mm256_abs_epi32(v);

	if (evenodd) {
		a = _mm256_and_si256(a, _mm256_set1_epi32((int)(2 * FULL - 1)));
		a = _mm256_min_epu32(a, _mm256_sub_epi32(_mm256_add_epi32(full, full), a));
	} else {
		a = _mm256_min_epu32(a, full);
	}
	a = _mm256_add_epi32(_mm256_sub_epi32(_mm256_slli_epi32(a, 8), a),
			     _mm256_set1_epi32((int)(FULL / 2)));
	return _mm256_srli_epi32(a, 2 * CELL_SHIFT + 1);
}

/* The running sums of eight cells after sum (its value in every lane), sum then the last. */
__attribute__((target("avx2"))) static inline __m256i prefix8(const uint32_t *acc, __m256i *sum)
{
	__m256i x = _mm256_loadu_si256((const __m256i *)acc);

	x = _mm256_add_epi32(x, _mm256_slli_si256(x, 4));
	x = _mm256_add_epi32(x, _mm256_slli_si256(x, 8));
	/* the low half's total into the high half */
	x = _mm256_add_epi32(x, _mm256_permute2x128_si256(_mm256_shuffle_epi32(x, 0xff), x, 0x08));
	x = _mm256_add_epi32(x, *sum);
	*sum = _mm256_permutevar8x32_epi32(x, _mm256_set1_epi32(7));
	return x;
}

/*
 * A row's n cells as coverage bytes at m, thirty-two a step, then eight,
 * zeroed as they are read; returns the cells done, and the sum after them.
 */
__attribute__((target("avx2"))) static int32_t sweep_row8(uint32_t *acc, uint8_t *m, int32_t n,
							  bool evenodd, uint32_t *sum_out)
{
	const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
	__m256i sum = _mm256_setzero_si256();
	int32_t c = 0;

	const __m256i zero = _mm256_setzero_si256();

	for (; c + 32 <= n; c += 32) {
		__m256i a = coverage8(prefix8(acc + c, &sum), evenodd);
		__m256i b = coverage8(prefix8(acc + c + 8, &sum), evenodd);
		__m256i e = coverage8(prefix8(acc + c + 16, &sum), evenodd);
		__m256i f = coverage8(prefix8(acc + c + 24, &sum), evenodd);

		for (int i = 0; i < 32; i += 8)
			_mm256_storeu_si256((__m256i *)(acc + c + i), zero);
		/* packs work within halves: bytes of a, b, e, f's low halves, then their high ones */
		__m256i bytes = _mm256_packus_epi16(_mm256_packs_epi32(a, b), _mm256_packs_epi32(e, f));

		_mm256_storeu_si256((__m256i *)(m + c), _mm256_permutevar8x32_epi32(bytes, order));
	}
	for (; c + 8 <= n; c += 8) {
		__m256i a = coverage8(prefix8(acc + c, &sum), evenodd);

		_mm256_storeu_si256((__m256i *)(acc + c), zero);
		__m128i w = _mm_packs_epi32(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));

		_mm_storel_epi64((__m128i *)(m + c), _mm_packus_epi16(w, w));
	}
	*sum_out = (uint32_t)_mm256_cvtsi256_si32(sum);
	return c;
}

/* A row's n cells as coverage bytes at m, thirty-two a step in AVX2; its stride cells zeroed. */
static void sweep_row(uint32_t *acc, uint8_t *m, int32_t n, int32_t stride, bool evenodd)
{
	uint32_t sum = 0;
	int32_t c = 0;

	if (__builtin_cpu_supports("avx2"))
		c = sweep_row8(acc, m, n, evenodd, &sum);
	sweep_cells(acc, m, c, n, sum, evenodd);
	memset(acc + n, 0, (size_t)(stride - n) * sizeof(*acc));
}
#else
/* A row's n cells as coverage bytes at m; its stride cells zeroed. */
static void sweep_row(uint32_t *acc, uint8_t *m, int32_t n, int32_t stride, bool evenodd)
{
	sweep_cells(acc, m, 0, n, 0, evenodd);
	memset(acc + n, 0, (size_t)(stride - n) * sizeof(*acc));
}
#endif

/* An edge's piece in a row with listed cells, as that row's active edge list holds it. */
struct titem {
	int32_t row, first_row;		/* the row; the edge's first row (its place in the list) */
	uint32_t id;
	struct row_piece p;		/* x0 .. x1 in the row; y0 == y1 for a horizontal edge */
};

static int item_order(const void *a, const void *b)
{
	const struct titem *p = a, *q = b;

	if (p->row != q->row)
		return p->row < q->row ? -1 : 1;
	if (p->first_row != q->first_row)
		return p->first_row < q->first_row ? -1 : 1;
	return p->id < q->id ? -1 : p->id > q->id;
}

static int cell_order(const void *a, const void *b)
{
	uint32_t p = *(const uint32_t *)a, q = *(const uint32_t *)b;

	return p < q ? -1 : p > q;
}

/* Whether the item's edge reaches cell c in its row, as fill_exact.c's add_piece or edge_flat adds it. */
static bool item_reaches(const struct titem *t, int32_t c)
{
	int32_t xl = t->p.x0 < t->p.x1 ? t->p.x0 : t->p.x1, xr = t->p.x0 < t->p.x1 ? t->p.x1 : t->p.x0;
	int32_t c0 = xl >> CELL_SHIFT, c1 = (xr - 1) >> CELL_SHIFT;

	if (t->p.y0 == t->p.y1)	/* horizontal: listed only off a row boundary */
		return c >= c0 && c <= c1;
	return c1 <= c0 ? c == c0 : c >= c0 && c <= c1;
}

/* Whether fill_exact tags cell c of the row whose items are t[0 .. n - 1] complex. */
static bool tag_cell(const struct tedge *ed, const struct titem *t, uint32_t n, int32_t c)
{
	uint32_t lo = 0, hi = 0;

	for (uint32_t i = 0; i < n; i++) {
		if (!item_reaches(&t[i], c))
			continue;
		if (!lo)
			lo = hi = t[i].id;
		else if (!(lo & TAG_COMPLEX) && !run_join(tedge_runs(ed), &lo, &hi, &ed[t[i].id - 1].run))
			lo |= TAG_COMPLEX;
	}
	return lo & TAG_COMPLEX;
}


/*
 * The items of the rows with listed cells (rows[r + 1] - rows[r] is 1 for
 * such a row r, rows[] their running count) into t, in edge order, made
 * by walking each edge again; returns how many.
 */
static uint32_t tag_items(const struct rings *rg, const int32_t *rows, int32_t ox, int32_t row0,
			  struct titem *t)
{
	const struct fix_point *v = rg->pts;
	uint32_t id = 0, n = 0;

	for (uint32_t k = 0; k < rg->ncontours; v += rg->counts[k], k++)
		for (uint32_t i = 0; i < rg->counts[k]; i++) {
			struct fix_point a = v[i], b = v[i + 1 < rg->counts[k] ? i + 1 : 0];
			int32_t y0 = a.y < b.y ? a.y : b.y, y1 = a.y < b.y ? b.y : a.y;

			id++;
			/*
			 * no listed row; a horizontal edge reaches cells only inside a row
			 * (one on the bottom of the last row lies past rows[])
			 */
			if (y0 == y1 ? !(y0 & (CELL_ONE - 1)) ||
					       rows[(y0 >> CELL_SHIFT) - row0 + 1] == rows[(y0 >> CELL_SHIFT) - row0]
				     : rows[((y1 - 1) >> CELL_SHIFT) - row0 + 1] == rows[(y0 >> CELL_SHIFT) - row0])
				continue;

			struct dedge e = edge_of(v, rg->counts[k], i, ox);
			int32_t y = e.y0 >> CELL_SHIFT, last = (e.y1 - 1) >> CELL_SHIFT;

			if (!e.dy) {
				t[n++] = (struct titem){ y, y, id, { e.x0, 0, e.x1, 0, e.dir } };
				continue;
			}
			for (; y <= last; y++) {
				int32_t top = y << CELL_SHIFT;
				int32_t ys = e.y0 > top ? e.y0 : top;
				int32_t ye = e.y1 < top + CELL_ONE ? e.y1 : top + CELL_ONE;
				int32_t xb = ye == e.y1 ? e.x1
							: e.x0 + (int32_t)(e.x1 > e.x0 ? e.q : -e.q);
				int64_t rem = e.rem + e.mod, carry = rem >= e.dy;

				if (rows[y - row0 + 1] > rows[y - row0])
					t[n++] = (struct titem){ y, e.y0 >> CELL_SHIFT, id,
								 { e.x, ys - top, xb, ye - top, e.dir } };
				e.x = xb;
				e.rem = rem - (e.dy & -carry);
				e.q += e.lift + carry;
			}
		}
	return n;
}

/* How many items tag_items makes. */
static uint32_t tag_count(const struct rings *rg, const int32_t *rows, int32_t row0)
{
	const struct fix_point *v = rg->pts;
	uint32_t n = 0;

	for (uint32_t k = 0; k < rg->ncontours; v += rg->counts[k], k++)
		for (uint32_t i = 0; i < rg->counts[k]; i++) {
			struct fix_point a = v[i], b = v[i + 1 < rg->counts[k] ? i + 1 : 0];
			int32_t y0 = a.y < b.y ? a.y : b.y, y1 = a.y < b.y ? b.y : a.y;

			if (y0 == y1) {
				n += (y0 & (CELL_ONE - 1)) &&
				     rows[(y0 >> CELL_SHIFT) - row0 + 1] > rows[(y0 >> CELL_SHIFT) - row0];
				continue;
			}
			n += (uint32_t)(rows[((y1 - 1) >> CELL_SHIFT) - row0 + 1] -
					rows[(y0 >> CELL_SHIFT) - row0]);
		}
	return n;
}

/*
 * The listed cells of d, whose mask bytes (row y of the grid at
 * m + y * stride) hold their summed coverage, given fill_exact's exact
 * overlap where it tags them complex. 0, or 1 without room.
 */
static int retag(struct raster_ctx *ctx, struct dense *d, const struct rings *rg, int32_t ox,
		 int32_t row0, int32_t nrows, uint8_t *m, int32_t stride, int32_t width,
		 bool evenodd)
{
	int32_t *rows = (int32_t *)(d->flagged + MAX_FLAGGED);
	uint32_t n, np, i = 0;
	struct tedge *ed;
	struct titem *t;
	struct row_piece *pc;

	qsort(d->flagged, d->nflagged, sizeof(*d->flagged), cell_order);
	memset(rows, 0, ((size_t)nrows + 1) * sizeof(*rows));
	for (uint32_t f = 0; f < d->nflagged; f++)
		rows[d->flagged[f] / (uint32_t)d->pitch + 1] = 1;
	for (int32_t r = 0; r < nrows; r++)
		rows[r + 1] += rows[r];
	n = tag_count(rg, rows, row0);
	if (raster_buf_reserve(&ctx->edges, rg->npts * sizeof(*ed) +
					    n * (sizeof(*t) + sizeof(*pc))))
		return 1;
	ed = ctx->edges.data;
	t = (struct titem *)(ed + rg->npts);
	pc = (struct row_piece *)(t + n);
	n = tag_items(rg, rows, ox, row0, t);
	qsort(t, n, sizeof(*t), item_order);
	for (uint32_t f = 0; f < d->nflagged; f++) {
		int32_t r = (int32_t)(d->flagged[f] / (uint32_t)d->pitch);
		int32_t c = (int32_t)(d->flagged[f] % (uint32_t)d->pitch);
		uint32_t j;

		while (i < n && t[i].row < r + row0)
			i++;
		for (j = i, np = 0; j < n && t[j].row == r + row0; j++)
			if (t[j].p.y0 != t[j].p.y1)
				pc[np++] = t[j].p;
		if (!tag_cell(ed, t + i, j - i, c) || c >= width)
			continue;

		int exact = overlap_coverage(pc, np, c, evenodd);

		if (exact >= 0)
			m[(size_t)r * (size_t)stride + (size_t)c] = (uint8_t)exact;
	}
	return 0;
}

/*
 * How fill_exact takes one ring that is not convex: 1 swept without tags
 * (its ring_simple finds it simple: star-shaped once straightened along
 * the box's sides), 0 with tags (too many points for its length to be
 * tested), -1 when only its test of every pair of edges would tell.
 * kept: room for the ring's points.
 */
static int ring_swept(const struct rings *rg, struct fix_point *kept)
{
	const struct fix_point *v = rg->pts;
	int32_t top = rg->box.y0 * (1 << rg->shift), bottom = rg->box.y1 * (1 << rg->shift);
	uint32_t n = rg->npts, m = 0;
	double len = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct fix_point a = v[i], b = v[i + 1 < n ? i + 1 : 0];
		int32_t y = a.y;

		len += fabs((double)b.x - a.x) + fabs((double)b.y - a.y);
		if ((y != top && y != bottom) || v[i ? i - 1 : n - 1].y != y || b.y != y)
			kept[m++] = a;
	}
	if (m >= 3 && ring_star_shaped(kept, m, 1))
		return 1;
	return m > SIMPLE_MAX_POINTS || (double)m * m > SIMPLE_COST * ldexp(len, -rg->shift) ? 0 : -1;
}

/* Every edge of the rings walked into d (their run_join edges into e), until too many cells are listed. */
static void walk_rings(struct dense *d, const struct rings *rg, struct tedge *e, int32_t ox,
		       int32_t row0)
{
	const struct fix_point *v = rg->pts;
	uint32_t id = d->base, local = 0;

	for (uint32_t k = 0; k < rg->ncontours && !d->bad; v += rg->counts[k], k++) {
		uint32_t n = rg->counts[k];

		contour_edges(v, n, local + 1, e + local);
		d->first = id + 1, d->n = n, d->steps = e + local;
		local += n;
		for (uint32_t i = 0; i < n && !d->bad; i++) {
			struct dedge w = edge_of(v, n, i, ox);

			id++;
			if (!w.dy)
				edge_flat(d, &w, row0, id);
			else if (w.y0 >> CELL_SHIFT == (w.y1 - 1) >> CELL_SHIFT)	/* within a row */
				add_piece(d, d->acc + (size_t)((w.y0 >> CELL_SHIFT) - row0) * (size_t)d->stride,
					  d->st + (size_t)((w.y0 >> CELL_SHIFT) - row0) * (size_t)d->pitch, &w,
					  w.x0, w.x1, w.dy, id);
			else
				edge_rows(d, &w, row0, id);
		}
	}
}

int fill_dense(struct raster_ctx *ctx, const struct rings *rg, const struct raster_mask *mask,
	       bool evenodd)
{
	int32_t gx0 = rg->min.x >> CELL_SHIFT, pitch = (rg->max.x >> CELL_SHIFT) - gx0 + 1;
	int32_t row0 = rg->min.y >> CELL_SHIFT;
	int32_t rows = ((rg->max.y + CELL_ONE - 1) >> CELL_SHIFT) - row0;
	int32_t stride = (pitch + 1 + 15) & ~15;
	int32_t width = rg->box.x1 - gx0 < pitch ? rg->box.x1 - gx0 : pitch;
	size_t cells = (size_t)rows * (size_t)stride, stamps = (size_t)rows * (size_t)pitch + 1;
	int swept = 0;
	struct dense d;

	if (rg->shift != CELL_SHIFT || cells > DENSE_MAX_CELLS)
		return 1;
	if (raster_buf_reserve_zeroed(&ctx->cells, cells * sizeof(uint32_t)) ||
	    raster_buf_reserve_zeroed(&ctx->dense_stamps, stamps * sizeof(struct stamp)) ||
	    raster_buf_reserve(&ctx->edges, rg->npts * sizeof(struct tedge)) ||
	    raster_buf_reserve(&ctx->order, (MAX_FLAGGED + (size_t)rows + 1) * sizeof(uint32_t)) ||
	    maybe_convex(rg, ctx->edges.data))
		return 1;
	if (rg->ncontours == 1)
		swept = ring_swept(rg, ctx->edges.data);
	d = (struct dense){ .acc = ctx->cells.data, .st = (struct stamp *)ctx->dense_stamps.data + 1,
			    .stride = stride, .pitch = pitch, .flagged = ctx->order.data };
	/* stamp 0 holds the last id given; ids past 2^31 start again from stamps all zero */
	d.base = ((struct stamp *)ctx->dense_stamps.data)->hi;
	if (d.base > (1u << 31) - rg->npts) {
		memset(ctx->dense_stamps.data, 0, ctx->dense_stamps.size);
		d.base = 0;
	}
	((struct stamp *)ctx->dense_stamps.data)->hi = d.base + rg->npts;
	walk_rings(&d, rg, ctx->edges.data, gx0 << CELL_SHIFT, row0);
	if (d.bad || (d.nflagged && swept < 0)) {
		memset(d.acc, 0, cells * sizeof(uint32_t));
		return 1;
	}
	for (int32_t y = 0; y < mask->height; y++) {
		uint8_t *m = mask->a + (size_t)y * (size_t)mask->stride;
		int32_t r = y - row0;

		if (r < 0 || r >= rows) {
			memset(m, 0, (size_t)mask->width);
			continue;
		}
		memset(m, 0, (size_t)gx0);
		sweep_row(d.acc + (size_t)r * (size_t)stride, m + gx0, width, stride, evenodd);
		memset(m + gx0 + width, 0, (size_t)(mask->width - gx0 - width));
	}
	if (d.nflagged && !swept)
		return retag(ctx, &d, rg, gx0 << CELL_SHIFT, row0, rows,
			     mask->a + (size_t)row0 * (size_t)mask->stride + gx0, mask->stride, width,
			     evenodd);
	return 0;
}
