// SPDX-License-Identifier: MIT
/* Adversarial legal requests: the state requests, then one draw of a family. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gen.h"
#include "proto.h"

/* The most pixels a generated layer has: 56 MiB at 8 bytes a pixel, within the memory cap. */
#define GEN_LAYER_PIXELS (7u << 20)
#define GEN_MAX_SIDE 16384
#define GEN_PI 3.14159265358979323846

static const char *const family_names[GEN_FAMILY_COUNT] = {
	[GEN_STROKE_POLYLINE] = "stroke polyline",
	[GEN_STROKE_SEGMENTS] = "stroke segments",
	[GEN_LONG_SEGMENTS] = "long segments",
	[GEN_FLAT_POLYGON] = "flat polygon",
	[GEN_TALL_POLYGON] = "tall polygon",
	[GEN_HUGE_POLYGON] = "huge polygon",
	[GEN_TINY_POLYGON] = "tiny polygon",
	[GEN_MANY_CONTOURS] = "many contours",
	[GEN_POLYGONS_BATCH] = "polygons batch",
	[GEN_ZIGZAG] = "zigzag",
	[GEN_MESH] = "mesh",
	[GEN_TESSELLATE] = "tessellate",
	[GEN_TEXTURE] = "texture",
};
static const char *const aa_names[PROTO_AA_COUNT] = {
	"none", "exact", "grid2", "grid4", "grid8", "grid16", "jitter", "stochastic", "adaptive",
};
static const char *const cap_names[PROTO_CAP_COUNT] = {"butt", "round", "square"};
static const char *const join_names[PROTO_JOIN_COUNT] = {"miter", "round", "bevel"};

const char *gen_family_name(enum gen_family f)
{
	return f < GEN_FAMILY_COUNT ? family_names[f] : "?";
}

struct box {
	double x0, y0, x1, y1;
};

/* One request being built: its randomness, the layer it draws on, its geometry. */
struct build {
	uint64_t rng;
	struct gen_request *r;
	double w, h; /* the layer */
	bool f64;
	bool i16; /* POLYLINE, SEGMENTS, POLYGON(S) as int16 points, rounded and clamped */
	int err;
	struct proto_point64 *pts; /* PROTO_MAX_POINTS */
	uint32_t *counts;	   /* PROTO_MAX_CONTOURS */
	uint32_t npts, ncounts;
};

/* splitmix64: every request's stream starts from its seed and index alone. */
static uint64_t rng_next(struct build *b)
{
	uint64_t z = (b->rng += 0x9e3779b97f4a7c15u);

	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
	return z ^ (z >> 31);
}

static double uniform(struct build *b)
{
	return (double)(rng_next(b) >> 11) * 0x1p-53;
}

static double between(struct build *b, double lo, double hi)
{
	return lo + (hi - lo) * uniform(b);
}

static double log_between(struct build *b, double lo, double hi)
{
	return exp(between(b, log(lo), log(hi)));
}

static uint32_t below(struct build *b, uint32_t n)
{
	return (uint32_t)(rng_next(b) % n);
}

static bool chance(struct build *b, double p)
{
	return uniform(b) < p;
}

/* A count in [lo, hi], log-uniform, and hi itself a quarter of the time: costs are at the limits.
 */
static uint32_t count_between(struct build *b, uint32_t lo, uint32_t hi)
{
	double shift = lo ? 0 : 1, n; /* from 0, log-uniform over 1 .. hi + 1 less one */

	if (hi <= lo || chance(b, 0.25))
		return hi > lo ? hi : lo;
	n = floor(log_between(b, lo + shift, hi + 1 + shift)) - shift;
	return n < lo ? lo : n > hi ? hi : (uint32_t)n;
}

static void say(struct build *b, const char *fmt, ...)
{
	struct gen_request *r = b->r;
	size_t len = strlen(r->what);
	va_list ap;

	if (len + 1 >= sizeof(r->what))
		return;
	va_start(ap, fmt);
	vsnprintf(r->what + len, sizeof(r->what) - len, fmt, ap);
	va_end(ap);
}

/* Append one message; a message over the limits is the generator's own error. */
static void put(struct build *b, uint16_t opcode, uint16_t flags, const void *payload,
		size_t payload_len, const void *tail, size_t tail_len)
{
	struct gen_request *r = b->r;
	size_t need = r->len + proto_message_size(payload_len, tail_len), n;

	if (b->err)
		return;
	if (need > r->cap) {
		size_t cap = proto_buffer_grow(r->cap, need, 4096);
		uint8_t *p = realloc(r->bytes, cap);

		if (!p) {
			b->err = -ENOMEM;
			return;
		}
		r->bytes = p;
		r->cap = cap;
	}
	n = proto_encode(r->bytes + r->len, r->cap - r->len, opcode, flags, payload, payload_len,
			 tail, tail_len);
	if (!n) {
		b->err = -EMSGSIZE;
		return;
	}
	r->len += n;
	r->messages++;
}

/* The most points a request of opcode takes after nc counts, in the build's encoding. */
static uint32_t max_points(const struct build *b, uint16_t opcode, uint32_t nc)
{
	size_t size = b->f64 ? sizeof(struct proto_point64) : sizeof(struct proto_point);
	size_t room = (PROTO_MAX_MESSAGE - sizeof(struct proto_header) - 4 - 4 * (size_t)nc) / size;

	if (opcode == PROTO_SEGMENTS)
		room &= ~(size_t)1;
	return room < PROTO_MAX_POINTS ? (uint32_t)room : PROTO_MAX_POINTS;
}

/* v rounded to the nearest int16, the range's ends beyond it. */
static int16_t to_i16(double v)
{
	return v >= 32767 ? 32767 : v <= -32768 ? -32768 : (int16_t)lround(v);
}

/* POLYLINE, SEGMENTS, POLYGON or POLYGONS of the build's counts and points. */
static void put_geometry(struct build *b, uint16_t opcode, uint16_t flags)
{
	bool i16 = b->i16 && opcode != PROTO_TESSELLATE; /* which does not take them */
	size_t size = b->f64 ? sizeof(struct proto_point64)
		      : i16  ? sizeof(struct proto_point16)
			     : sizeof(struct proto_point);
	size_t head = 4 * (size_t)b->ncounts, len = head + size * b->npts;
	uint8_t *tail = malloc(len ? len : 1);
	uint32_t count = b->ncounts;

	if (!tail) {
		b->err = -ENOMEM;
		return;
	}
	if (opcode == PROTO_POLYLINE || opcode == PROTO_SEGMENTS)
		count = opcode == PROTO_POLYLINE ? b->npts : b->npts / 2;
	memcpy(tail, b->counts, head);
	for (uint32_t i = 0; i < b->npts; i++) {
		struct proto_point f = {(float)b->pts[i].x, (float)b->pts[i].y};
		struct proto_point16 k = {to_i16(b->pts[i].x), to_i16(b->pts[i].y)};

		if (b->f64)
			memcpy(tail + head + i * size, &b->pts[i], size);
		else if (i16)
			memcpy(tail + head + i * size, &k, size);
		else
			memcpy(tail + head + i * size, &f, size);
	}
	put(b, opcode, flags | (b->f64 ? PROTO_F64 : i16 ? PROTO_I16 : 0), &count, sizeof(count),
	    tail, len);
	free(tail);
	say(b, ", %u points%s", b->npts, b->f64 ? " (f64)" : i16 ? " (i16)" : "");
}

/* Sometimes a layer up to 16,384 wide, within the memory cap. */
static void put_layer(struct build *b)
{
	uint32_t w = chance(b, 0.4) ? GEN_MAX_SIDE : (uint32_t)log_between(b, 1, GEN_MAX_SIDE);
	uint32_t hmax = GEN_LAYER_PIXELS / w < GEN_MAX_SIDE ? GEN_LAYER_PIXELS / w : GEN_MAX_SIDE;
	uint32_t h = chance(b, 0.3) ? hmax : (uint32_t)log_between(b, 1, hmax);
	struct proto_set_layer l = {(int32_t)below(b, 1600) - 800,
				    (int32_t)below(b, 960) - 480,
				    w,
				    h,
				    -(int32_t)below(b, 100),
				    1};

	put(b, PROTO_SET_LAYER, 0, &l, sizeof(l), NULL, 0);
	b->w = w;
	b->h = h;
	say(b, ", layer %ux%u at %d,%d", w, h, l.x, l.y);
}

/* Sometimes a clip, down to a row or a column. */
static void put_clip(struct build *b)
{
	struct proto_set_clip k = {(int32_t)between(b, -b->w / 4, b->w),
				   (int32_t)between(b, -b->h / 4, b->h),
				   (uint32_t)log_between(b, 1, 2 * b->w + 1),
				   (uint32_t)log_between(b, 1, 2 * b->h + 1)};

	put(b, PROTO_SET_CLIP, 0, &k, sizeof(k), NULL, 0);
	say(b, ", clip %ux%u at %d,%d", k.w, k.h, k.x, k.y);
}

/* Teeth of put_target's comb, at most. */
#define GEN_COMB_TEETH 1024

/*
 * A target whose stencil cuts every row into runs of one pixel: the
 * stencil tested always and incremented where drawn, first through a comb
 * of teeth half their pitch wide over the whole layer (aliased, the AA
 * mode aa set again after it); sometimes the clip mask too, intersected.
 * Each pixel the draw then covers is tested, written and blended on its
 * own (the target's costliest case).
 */
static void put_target(struct build *b, const struct proto_set_aa *aa, bool mask)
{
	struct proto_set_aa none = {PROTO_AA_NONE, aa->seed};
	struct proto_set_stencil st = {1, PROTO_DEPTH_ALWAYS, 1, 0xff, 0xff, 0,
				       PROTO_STENCIL_KEEP, PROTO_STENCIL_INCR, 0};
	struct proto_set_mask mk = {1, 1, PROTO_MASK_INTERSECT};
	uint32_t teeth = b->w / 2 < GEN_COMB_TEETH ? (b->w + 1) / 2 : GEN_COMB_TEETH;
	float pitch = (float)b->w / (float)teeth;
	size_t head = 4 * (size_t)teeth, len = head + 4 * teeth * sizeof(struct proto_point);
	uint8_t *tail = malloc(len);

	if (!tail) {
		b->err = -ENOMEM;
		return;
	}
	for (uint32_t i = 0; i < teeth; i++) {
		float x = (float)i * pitch, y = (float)b->h;
		struct proto_point q[4] = {{x, 0}, {x + pitch / 2, 0}, {x + pitch / 2, y}, {x, y}};

		memcpy(tail + 4 * (size_t)i, &(uint32_t){4}, 4);
		memcpy(tail + head + i * sizeof(q), q, sizeof(q));
	}
	put(b, PROTO_SET_STENCIL, 0, &st, sizeof(st), NULL, 0);
	if (mask)
		put(b, PROTO_SET_MASK, 0, &mk, sizeof(mk), NULL, 0);
	put(b, PROTO_SET_AA, 0, &none, sizeof(none), NULL, 0);
	put(b, PROTO_POLYGON, 0, &teeth, sizeof(teeth), tail, len);
	put(b, PROTO_SET_AA, 0, aa, sizeof(*aa), NULL, 0);
	free(tail);
	say(b, ", through a stencil of %u-tooth comb%s", teeth, mask ? " and a mask" : "");
}

/* The state every draw sets: layer and clip sometimes, AA, fill rule, colour, encoding. */
static void put_state(struct build *b)
{
	static const uint32_t alphas[] = {0xff, 0x80, 0x01};
	struct proto_set_aa aa = {below(b, PROTO_AA_COUNT), (uint32_t)rng_next(b)};
	struct proto_set_fill_rule rule = {below(b, PROTO_FILL_COUNT)};
	uint32_t alpha = chance(b, 0.75) ? alphas[below(b, 3)] : below(b, 256);
	struct proto_set_color color = {alpha << 24 | ((uint32_t)rng_next(b) & 0xffffff)};

	if (chance(b, 0.15))
		put_layer(b);
	if (chance(b, 0.15))
		put_clip(b);
	put(b, PROTO_SET_AA, 0, &aa, sizeof(aa), NULL, 0);
	put(b, PROTO_SET_FILL_RULE, 0, &rule, sizeof(rule), NULL, 0);
	put(b, PROTO_SET_COLOR, 0, &color, sizeof(color), NULL, 0);
	b->f64 = chance(b, 0.3);
	/* from a value drawn already, so that the stream of every other choice stays as it was */
	b->i16 = !b->f64 && (aa.seed & 3) == 0;
	say(b, ", aa %s, %s, alpha %u", aa_names[aa.mode], rule.rule ? "even-odd" : "nonzero",
	    alpha);
	/* an eighth of the draws through a target, likewise */
	if ((aa.seed >> 2 & 7) == 0)
		put_target(b, &aa, aa.seed >> 5 & 1);
}

/* A stroke of width 1e-3 ... 1e7 (log-uniform; 1e7 itself a tenth of the time), any cap and join.
 */
static void put_stroke(struct build *b)
{
	float width = chance(b, 0.1) ? 1e7f : (float)log_between(b, 1e-3, 1e7);
	struct proto_set_stroke st = {width, below(b, PROTO_CAP_COUNT), below(b, PROTO_JOIN_COUNT),
				      (float)log_between(b, 1, 1e4)};

	put(b, PROTO_SET_STROKE, 0, &st, sizeof(st), NULL, 0);
	say(b, ", width %g, cap %s, join %s, miter %g", st.width, cap_names[st.cap],
	    join_names[st.join], st.miter_limit);
}

static struct box layer_box(const struct build *b)
{
	return (struct box){0, 0, b->w, b->h};
}

/* A box about the layer's centre reaching +-reach. */
static struct box reach_box(const struct build *b, double reach)
{
	return (struct box){b->w / 2 - reach, b->h / 2 - reach, b->w / 2 + reach, b->h / 2 + reach};
}

/* How far huge geometry reaches: float32 to 1e7, float64 to 1e15. */
static double huge_reach(struct build *b)
{
	return log_between(b, 1e3, b->f64 && chance(b, 0.5) ? 1e15 : 1e7);
}

/*
 * n points in box: scattered, a random walk, or a star winding turns
 * times about its centre (radii alternating: many crossings).
 */
static void shape(struct build *b, struct proto_point64 *p, uint32_t n, struct box box)
{
	double w = box.x1 - box.x0, h = box.y1 - box.y0;
	uint32_t kind = below(b, 3), turns = chance(b, 0.5) ? 1 : count_between(b, 1, 1000);
	double step = log_between(b, 1e-3, 1 + (w > h ? w : h));
	struct proto_point64 at = {between(b, box.x0, box.x1), between(b, box.y0, box.y1)};

	for (uint32_t i = 0; i < n; i++) {
		double a = 2 * GEN_PI * turns * i / n, r = i % 2 ? 0.5 : uniform(b) * 0.5;

		if (kind == 0) {
			at = (struct proto_point64){between(b, box.x0, box.x1),
						    between(b, box.y0, box.y1)};
		} else if (kind == 1) {
			at.x = fmin(fmax(at.x + between(b, -step, step), box.x0), box.x1);
			at.y = fmin(fmax(at.y + between(b, -step, step), box.y0), box.y1);
		} else {
			at = (struct proto_point64){box.x0 + w * (0.5 + r * cos(a)),
						    box.y0 + h * (0.5 + r * sin(a))};
		}
		p[i] = at;
	}
}

static void stroke_polyline(struct build *b)
{
	bool closed = chance(b, 0.5);
	double reach = log_between(b, 1, 1e7);

	put_stroke(b);
	b->npts = count_between(b, 2, max_points(b, PROTO_POLYLINE, 0));
	shape(b, b->pts, b->npts, chance(b, 0.6) ? layer_box(b) : reach_box(b, reach));
	put_geometry(b, PROTO_POLYLINE, closed ? PROTO_POLYLINE_CLOSED : 0);
	say(b, ", %s", closed ? "closed" : "open");
}

/*
 * count segments from a point of box at a length of up to len in any
 * direction, or (through) of len both ways about it.
 */
static void segment_points(struct build *b, uint32_t count, struct box box, double len,
			   bool through)
{
	b->npts = 2 * count;
	for (uint32_t i = 0; i < b->npts; i += 2) {
		double a = between(b, 0, 2 * GEN_PI), l = through ? len : log_between(b, 1e-3, len);
		struct proto_point64 c = {between(b, box.x0, box.x1), between(b, box.y0, box.y1)};

		if (chance(b, 0.2))
			a = below(b, 8) * GEN_PI / 4; /* axis-aligned and diagonal ones too */
		b->pts[i] = (struct proto_point64){c.x + l * cos(a), c.y + l * sin(a)};
		b->pts[i + 1] =
			through ? (struct proto_point64){c.x - l * cos(a), c.y - l * sin(a)} : c;
	}
}

static uint32_t segment_count(struct build *b)
{
	return count_between(b, 1, max_points(b, PROTO_SEGMENTS, 0) / 2);
}

/* LINE of the build's first two points. */
static void put_line(struct build *b)
{
	if (b->f64) {
		struct proto_line64 l = {b->pts[0], b->pts[1]};

		put(b, PROTO_LINE, PROTO_F64, &l, sizeof(l), NULL, 0);
	} else {
		struct proto_line l = {{(float)b->pts[0].x, (float)b->pts[0].y},
				       {(float)b->pts[1].x, (float)b->pts[1].y}};

		put(b, PROTO_LINE, 0, &l, sizeof(l), NULL, 0);
	}
	say(b, ", one LINE%s", b->f64 ? " (f64)" : "");
}

static void stroke_segments(struct build *b)
{
	double len = log_between(b, 1e-3, 2e3);

	put_stroke(b);
	segment_points(b, segment_count(b), layer_box(b), len, false);
	put_geometry(b, PROTO_SEGMENTS, 0);
	say(b, ", lengths up to %g", len);
}

/* Segments through the layer reaching +-1e7 (1e15 in float64) both ways; or one LINE. */
static void long_segments(struct build *b)
{
	double reach = huge_reach(b);

	put_stroke(b);
	if (chance(b, 0.15)) {
		segment_points(b, 1, layer_box(b), reach, true);
		put_line(b);
	} else {
		segment_points(b, segment_count(b), layer_box(b), reach, true);
		put_geometry(b, PROTO_SEGMENTS, 0);
	}
	say(b, ", reach %g", reach);
}

/* Edges within one or a few rows (tall: columns), across the layer or +-1e7. */
static void flat(struct build *b, bool tall)
{
	static const double spans[] = {0, 1.0 / 256, 1.0 / 16, 0.5, 1, 3};
	double span = spans[below(b, 6)], across = b->w, along = b->h, lo = 0;
	bool alternate = chance(b, 0.5);
	double at;

	if (tall) {
		across = b->h;
		along = b->w;
	}
	if (chance(b, 0.3)) {
		lo = -1e7;
		across = 2e7;
	}
	at = floor(between(b, 0, along)) + (chance(b, 0.5) ? 0.5 : between(b, 0, 1));
	b->npts = count_between(b, 3, max_points(b, PROTO_POLYGON, 1));
	b->counts[0] = b->npts;
	b->ncounts = 1;
	for (uint32_t i = 0; i < b->npts; i++) {
		double u = alternate ? lo + across * (i % 2) : between(b, lo, lo + across);
		double v = at + (alternate ? span * (i % 4) / 3 : between(b, 0, span));

		b->pts[i] = tall ? (struct proto_point64){v, u} : (struct proto_point64){u, v};
	}
	put_geometry(b, PROTO_POLYGON, 0);
	say(b, ", %s within %g px at %g across %g", tall ? "columns" : "rows", span, at, across);
}

static void flat_polygon(struct build *b)
{
	flat(b, false);
}

static void tall_polygon(struct build *b)
{
	flat(b, true);
}

static void huge_polygon(struct build *b)
{
	double reach = huge_reach(b);

	b->npts = count_between(b, 3, max_points(b, PROTO_POLYGON, 1));
	b->counts[0] = b->npts;
	b->ncounts = 1;
	shape(b, b->pts, b->npts, reach_box(b, reach));
	put_geometry(b, PROTO_POLYGON, 0);
	say(b, ", reach %g", reach);
}

static void tiny_polygon(struct build *b)
{
	double size = log_between(b, 1e-6, 1);
	double x = between(b, 0, b->w), y = between(b, 0, b->h);

	b->npts = count_between(b, 3, max_points(b, PROTO_POLYGON, 1));
	b->counts[0] = b->npts;
	b->ncounts = 1;
	shape(b, b->pts, b->npts, (struct box){x, y, x + size, y + size});
	put_geometry(b, PROTO_POLYGON, 0);
	say(b, ", within %g px at %g,%g", size, x, y);
}

/*
 * Up to PROTO_MAX_CONTOURS contours of equal counts: each in a box of its
 * own somewhere on the layer, or all over the whole layer (or beyond).
 */
static void contours(struct build *b, uint16_t opcode)
{
	uint32_t nc = count_between(b, 1, PROTO_MAX_CONTOURS);
	uint32_t each = count_between(b, 1, max_points(b, opcode, nc) / nc);
	double size = log_between(b, 1e-3, 2 * (b->w > b->h ? b->w : b->h));
	bool everywhere = chance(b, 0.3);

	b->ncounts = nc;
	b->npts = nc * each;
	for (uint32_t i = 0; i < nc; i++) {
		double x = between(b, -size / 2, b->w), y = between(b, -size / 2, b->h);
		struct box box =
			everywhere ? reach_box(b, size) : (struct box){x, y, x + size, y + size};

		b->counts[i] = each;
		shape(b, b->pts + (size_t)i * each, each, box);
	}
	put_geometry(b, opcode, 0);
	say(b, ", %u of %u points, %s %g px", nc, each, everywhere ? "all over" : "each within",
	    size);
}

static void many_contours(struct build *b)
{
	contours(b, PROTO_POLYGON);
}

static void polygons_batch(struct build *b)
{
	contours(b, PROTO_POLYGONS);
}

/* Points going back and forth between two or three places, each repeated. */
static void zigzag(struct build *b)
{
	bool stroke = chance(b, 0.6);
	uint32_t places = 2 + below(b, 2), repeat = count_between(b, 1, 8);
	double size = log_between(b, 1e-3, 100);
	double x = between(b, 0, b->w), y = between(b, 0, b->h);
	struct proto_point64 at[3];

	for (uint32_t i = 0; i < places; i++)
		at[i] = (struct proto_point64){x + between(b, 0, size), y + between(b, 0, size)};
	if (stroke)
		put_stroke(b);
	b->npts = count_between(b, 3, max_points(b, stroke ? PROTO_POLYLINE : PROTO_POLYGON, 1));
	for (uint32_t i = 0; i < b->npts; i++)
		b->pts[i] = at[i / repeat % places];
	b->counts[0] = b->npts;
	b->ncounts = !stroke;
	put_geometry(b, stroke ? PROTO_POLYLINE : PROTO_POLYGON, 0);
	say(b, ", %s between %u places within %g px, each %u times", stroke ? "stroked" : "filled",
	    places, size, repeat);
}

/* A mesh being built: its vertices (those of b->pts, with z, w and colour) and indices. */
struct gen_mesh {
	struct proto_mesh h;
	double *z, *w;
	uint32_t *idx; /* h.nindices */
};

/* Bytes of a vertex of attrs in the build's encoding. */
static size_t vertex_bytes(const struct build *b, uint16_t attrs)
{
	size_t coords = 2 + !!(attrs & PROTO_VERTEX_Z) + !!(attrs & PROTO_VERTEX_W) +
			2 * !!(attrs & PROTO_VERTEX_UV);

	return coords * (b->f64 ? 8 : 4) + (attrs & PROTO_VERTEX_COLOR ? 4 : 0);
}

static size_t put_coord(const struct build *b, uint8_t *at, double v)
{
	float f = (float)v;

	memcpy(at, b->f64 ? (const void *)&v : (const void *)&f, b->f64 ? 8 : 4);
	return b->f64 ? 8 : 4;
}

/* MESH of the build's points as vertices and m's attributes and indices. */
static void put_mesh(struct build *b, const struct gen_mesh *m)
{
	size_t vb = vertex_bytes(b, m->h.attrs), ib = (size_t)m->h.nindices * m->h.index_size;
	size_t len = vb * m->h.nvertices + ((ib + 3) & ~(size_t)3), n = 0;
	uint8_t *tail = calloc(len ? len : 1, 1);

	if (!tail) {
		b->err = -ENOMEM;
		return;
	}
	for (uint32_t i = 0; i < m->h.nvertices; i++) {
		uint32_t color = (uint32_t)rng_next(b);

		n += put_coord(b, tail + n, b->pts[i].x);
		n += put_coord(b, tail + n, b->pts[i].y);
		if (m->h.attrs & PROTO_VERTEX_Z)
			n += put_coord(b, tail + n, m->z[i]);
		if (m->h.attrs & PROTO_VERTEX_W)
			n += put_coord(b, tail + n, m->w[i]);
		if (m->h.attrs & PROTO_VERTEX_UV) {
			n += put_coord(b, tail + n, uniform(b));
			n += put_coord(b, tail + n, uniform(b));
		}
		if (m->h.attrs & PROTO_VERTEX_COLOR) {
			memcpy(tail + n, &color, 4);
			n += 4;
		}
	}
	for (uint32_t i = 0; i < m->h.nindices; i++) {
		uint16_t s16 = (uint16_t)m->idx[i];

		memcpy(tail + n,
		       m->h.index_size == 2 ? (const void *)&s16 : (const void *)&m->idx[i],
		       m->h.index_size);
		n += m->h.index_size;
	}
	put(b, PROTO_MESH, b->f64 ? PROTO_F64 : 0, &m->h, sizeof(m->h), tail, len);
	free(tail);
}

/* Sometimes a depth state (any func and write flag) and a CLEAR_DEPTH before a mesh. */
static void put_depth(struct build *b)
{
	struct proto_set_depth sd = {chance(b, 0.6), below(b, PROTO_DEPTH_FUNC_COUNT),
				     chance(b, 0.7)};
	struct proto_clear_depth cd = {(float)between(b, -1, 2)};

	put(b, PROTO_SET_DEPTH, 0, &sd, sizeof(sd), NULL, 0);
	if (sd.enable && chance(b, 0.3))
		put(b, PROTO_CLEAR_DEPTH, 0, &cd, sizeof(cd), NULL, 0);
	say(b, ", depth %s func %u write %u", sd.enable ? "on" : "off", sd.func, sd.write);
}

/*
 * Mesh vertices: scattered over the layer, far beyond it (to +-1e7, 1e15
 * in float64), all over the layer (full-surface triangles of a few
 * vertices), or a fan of slivers from one corner to the far side.
 */
static uint32_t mesh_vertices(struct build *b, uint32_t n, const char **kind)
{
	uint32_t k = below(b, 4);

	if (k == 0) {
		*kind = "scattered";
		shape(b, b->pts, n, layer_box(b));
	} else if (k == 1) {
		*kind = "huge";
		shape(b, b->pts, n, reach_box(b, huge_reach(b)));
	} else if (k == 2) {
		*kind = "full-surface";
		n = n < 8 ? n : 8;
		shape(b, b->pts, n, reach_box(b, 2 * (b->w > b->h ? b->w : b->h)));
	} else {
		*kind = "slivers";
		b->pts[0] = (struct proto_point64){0, 0};
		for (uint32_t i = 1; i < n; i++)
			b->pts[i] = (struct proto_point64){b->w, b->h * i / n};
	}
	return n;
}

/*
 * The vertices as a grid of cols x rows cells over the layer or a part
 * of it and the indices its cells, two triangles each: every inner edge is
 * shared and drops out of the outline an antialiased mesh's coverage is
 * filled from (band.c costs only what is left), cells down to a thousandth
 * of a pixel along either axis. Within m's vertices and indices.
 */
static void grid_mesh(struct build *b, struct gen_mesh *m, const char **kind)
{
	uint32_t cells = m->h.nindices / 6, cols, rows;
	double aspect = log_between(b, 1e-3, 1e3), x0, y0, x1, y1;

	cols = (uint32_t)fmax(1, fmin(sqrt(cells * aspect), 65535));
	rows = cells / cols ? cells / cols : 1;
	while ((uint64_t)(cols + 1) * (rows + 1) > m->h.nvertices ||
	       6ull * cols * rows > m->h.nindices) {
		if (cols >= rows)
			cols = cols > 1 ? cols / 2 : 1;
		else
			rows = rows > 1 ? rows / 2 : 1;
		if (cols == 1 && rows == 1)
			break;
	}
	x0 = between(b, 0, b->w / 2), y0 = between(b, 0, b->h / 2);
	x1 = x0 + log_between(b, 1e-3, b->w - x0), y1 = y0 + log_between(b, 1e-3, b->h - y0);
	if (chance(b, 0.4))
		x0 = y0 = 0, x1 = b->w, y1 = b->h;
	for (uint32_t j = 0; j <= rows; j++)
		for (uint32_t i = 0; i <= cols; i++)
			b->pts[j * (cols + 1) + i] = (struct proto_point64){
				x0 + (x1 - x0) * i / cols, y0 + (y1 - y0) * j / rows};
	m->h.topology = PROTO_TOPO_LIST;
	m->h.nindices = 6 * cols * rows;
	for (uint32_t j = 0, n = 0; j < rows; j++) {
		for (uint32_t i = 0; i < cols; i++, n += 6) {
			uint32_t a = j * (cols + 1) + i, c = a + cols + 1;
			uint32_t e[6] = {a, a + 1, c + 1, a, c + 1, c};

			memcpy(m->idx + n, e, sizeof(e));
		}
	}
	*kind = "grid";
	say(b, ", %u x %u cells over %g x %g px", cols, rows, x1 - x0, y1 - y0);
}

/*
 * MESH of any topology, attributes and index size, as many triangles as a
 * message holds (u16 indices over a few full-surface vertices: 80,000 of
 * them), or a grid whose triangles share their edges, with any depth
 * state.
 */
static void mesh(struct build *b)
{
	static const char *const topo[] = {"list", "strip", "fan"};
	struct gen_mesh m = {
		.h = {.attrs = (uint16_t)below(b, 16), .topology = (uint8_t)below(b, 3)}};
	uint32_t most, n, count;
	const char *kind;
	size_t vb;

	put_depth(b);
	if (chance(b, 0.7))
		m.h.attrs |= PROTO_VERTEX_COLOR;
	vb = vertex_bytes(b, m.h.attrs);
	m.h.index_size = chance(b, 0.5) ? (uint8_t)(2 + 2 * below(b, 2)) : 0;
	most = (uint32_t)((PROTO_MAX_MESSAGE - 64) / (vb + m.h.index_size));
	most = most < PROTO_MAX_POINTS ? most : PROTO_MAX_POINTS;
	n = mesh_vertices(b, count_between(b, 3, most), &kind);
	m.h.nvertices = n;
	count = m.h.index_size ? (uint32_t)((PROTO_MAX_MESSAGE - 64 - vb * n) / m.h.index_size) : n;
	count = count_between(b, 3, count);
	if (m.h.topology == PROTO_TOPO_LIST)
		count -= count % 3;
	m.z = malloc(sizeof(double) * n);
	m.w = malloc(sizeof(double) * n);
	m.idx = malloc(sizeof(uint32_t) * (m.h.index_size ? count : 1));
	if (!m.z || !m.w || !m.idx) {
		b->err = -ENOMEM;
		goto out;
	}
	for (uint32_t i = 0; i < n; i++)
		m.z[i] = between(b, -1, 2), m.w[i] = log_between(b, 1e-3, 1e3);
	if (m.h.index_size && n >= 4 && count >= 6 && chance(b, 0.3)) {
		m.h.nindices = count;
		grid_mesh(b, &m, &kind);
	} else if (m.h.index_size) {
		m.h.nindices = count; /* n <= PROTO_MAX_POINTS: every index fits u16 */
		for (uint32_t i = 0; i < count; i++)
			m.idx[i] = below(b, n);
	} else if (m.h.topology == PROTO_TOPO_LIST) {
		m.h.nvertices = n - n % 3;
	}
	put_mesh(b, &m);
	say(b, ", %s %s of %u vertices, %u indices of %u bytes, attrs %#x%s", kind,
	    topo[m.h.topology], m.h.nvertices, m.h.nindices, m.h.index_size, m.h.attrs,
	    b->f64 ? " (f64)" : "");
out:
	free(m.z);
	free(m.w);
	free(m.idx);
}

/*
 * TESSELLATE of contours scattered, walked or wound over the layer or far
 * beyond (a random polygon of 65,536 points has about 10^9 crossings); or
 * such a POLYGON filled by the tessellate method.
 */
static void tessellate(struct build *b)
{
	bool fill = chance(b, 0.4);
	uint16_t opcode = fill ? PROTO_POLYGON : PROTO_TESSELLATE;
	uint32_t nc = chance(b, 0.7) ? 1 : count_between(b, 1, PROTO_MAX_CONTOURS);
	uint32_t each = count_between(b, 3, max_points(b, opcode, nc) / nc);
	struct box box = chance(b, 0.7) ? layer_box(b) : reach_box(b, huge_reach(b));

	if (fill)
		put(b, PROTO_SET_FILL_METHOD, 0, &(struct proto_set_fill_method){1},
		    sizeof(struct proto_set_fill_method), NULL, 0);
	b->ncounts = nc;
	b->npts = nc * each;
	for (uint32_t i = 0; i < nc; i++) {
		b->counts[i] = each;
		shape(b, b->pts + (size_t)i * each, each, box);
	}
	put_geometry(b, opcode, 0);
	say(b, ", %s, %u contours of %u points over %g px", fill ? "filled" : "TESSELLATE", nc,
	    each, box.x1 - box.x0);
}

/* One of the ids 1 .. n. */
static uint32_t texture_id(struct build *b, uint32_t n)
{
	return 1 + below(b, n);
}

/*
 * Bytes a texture may take on the build's layer, with room to spare (the
 * daemon's memory limit less the input buffer, the event queue and the
 * layer, and 2 MiB): one larger may be refused, and is not drawn.
 */
static double texture_room(const struct build *b)
{
	return (64 << 20) - (1 << 20) - (256 << 10) - 8 * b->w * b->h - (2 << 20);
}

/*
 * TEXTURE of w x h of format, then TEXTURE_DATA bands of rows, a message's
 * worth each, sent when the texture fits (bands of one refused would name
 * a texture that does not exist, an ERROR STATE by design).
 */
static double big_texture(struct build *b, uint32_t id)
{
	uint32_t format = 1 + below(b, PROTO_TEXEL_END - 1), bpp = proto_texel_bpp(format);
	struct proto_texture t = {id, chance(b, 0.25) ? 16384 : (uint32_t)log_between(b, 1, 16384),
				  chance(b, 0.25) ? 16384 : (uint32_t)log_between(b, 1, 16384),
				  format};
	uint32_t room = (PROTO_MAX_MESSAGE - 64) / (t.width * bpp), bands = count_between(b, 0, 16);
	uint8_t *rows = malloc(PROTO_MAX_MESSAGE);

	put(b, PROTO_TEXTURE, 0, &t, sizeof(t), NULL, 0);
	for (uint32_t i = 0; rows && i < bands; i++) {
		struct proto_texture_rect r = {id, format, 0, below(b, t.height), t.width, 0};

		r.h = t.height - r.y < room ? t.height - r.y : room;
		for (size_t k = 0; k < (size_t)r.w * r.h * bpp; k++)
			rows[k] = (uint8_t)rng_next(b);
		if (4.0 * t.width * t.height <= texture_room(b))
			put(b, PROTO_TEXTURE_DATA, 0, &r, sizeof(r), rows, (size_t)r.w * r.h * bpp);
	}
	free(rows);
	say(b, ", texture %ux%u format %u, %u bands", t.width, t.height, format, bands);
	return 4.0 * t.width * t.height;
}

/*
 * TEXTURE_MEMFD of a sparse memfd the sender makes: up to 4096 a side,
 * rows up to 4 GiB apart from an offset up to 2^40 (in place or
 * converted), the file exactly as long or longer, sealed against shrinking
 * and sometimes writing; *damages whole-texture TEXTURE_DAMAGEs of
 * damage_all are to follow when it fits. Its bytes in the daemon.
 */
static struct proto_texture_rect damage_all;

static double memfd_texture(struct build *b, uint32_t id, uint32_t *damages)
{
	uint32_t format = 1 + below(b, PROTO_TEXEL_END - 1), bpp = proto_texel_bpp(format);
	struct proto_texture_memfd m = {id, (uint32_t)log_between(b, 1, 4096),
					(uint32_t)log_between(b, 1, 4096), format, 0, 0, 0};
	uint64_t row = (uint64_t)m.width * bpp, end;

	m.stride = (uint32_t)row;
	if (chance(b, 0.3))
		m.stride = (uint32_t)fmin(row + log_between(b, 1, 4294967295.0 - row), 4294967292.0);
	if (chance(b, 0.5))
		m.stride &= ~3u;
	m.stride = m.stride < row ? (uint32_t)row : m.stride;
	m.offset = chance(b, 0.5) ? 0 : (uint64_t)log_between(b, 1, 0x1p40);
	if (chance(b, 0.5))
		m.offset &= ~(uint64_t)3;
	end = m.offset + (uint64_t)(m.height - 1) * m.stride + row;
	b->r->memfd_at = (long)b->r->len;
	b->r->memfd_size = chance(b, 0.7) ? end : end + (uint64_t)log_between(b, 1, 0x1p30);
	b->r->memfd_seals = F_SEAL_SHRINK | (chance(b, 0.5) ? F_SEAL_WRITE : 0);
	put(b, PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m), NULL, 0);
	*damages = chance(b, 0.5) ? 0 : count_between(b, 1, 200);
	say(b, ", memfd %ux%u format %u stride %u offset %llu of %llu bytes%s, %u damages",
	    m.width, m.height, format, m.stride, (unsigned long long)m.offset,
	    (unsigned long long)b->r->memfd_size,
	    b->r->memfd_seals & F_SEAL_WRITE ? " sealed" : "", *damages);
	damage_all = (struct proto_texture_rect){id, 0, 0, 0, m.width, m.height};
	/* its mapping from the page its rows start in, and its copy unless sampled in place */
	return (double)(end - (m.offset & ~(uint64_t)4095)) +
	       (format == PROTO_TEXEL_ARGB8888_PREMUL && m.offset % 4 == 0 && m.stride % 4 == 0
			? 0
			: 4.0 * m.width * m.height);
}

/* Four corners in order around a convex quad: on an ellipse, at increasing angles. */
static void convex_quad(struct build *b, struct proto_point64 q[4])
{
	uint32_t kind = below(b, 4);
	double r = kind == 0 ? log_between(b, 1e-2, 1) : kind == 1 ? huge_reach(b) : b->w;
	double cx = between(b, 0, b->w), cy = between(b, 0, b->h), ry = r * log_between(b, 0.1, 10);
	double a = between(b, 0, 2 * GEN_PI);

	if (kind == 3) { /* the layer's own rectangle, 1:1 or not */
		q[0] = (struct proto_point64){0, 0}, q[1] = (struct proto_point64){b->w, 0};
		q[2] = (struct proto_point64){b->w, b->h}, q[3] = (struct proto_point64){0, b->h};
		return;
	}
	for (int i = 0; i < 4; i++) {
		q[i] = (struct proto_point64){cx + r * cos(a), cy + ry * sin(a)};
		a += between(b, GEN_PI / 6, GEN_PI / 2);
	}
}

/* IMAGE of id into a convex quad, any filter. */
static void put_image(struct build *b, uint32_t id)
{
	struct proto_point64 q[4];
	struct proto_image i = {id, below(b, PROTO_FILTER_COUNT)};
	uint8_t tail[64];
	size_t n = 0;

	convex_quad(b, q);
	for (int k = 0; k < 4; k++) {
		n += put_coord(b, tail + n, q[k].x);
		n += put_coord(b, tail + n, q[k].y);
	}
	put(b, PROTO_IMAGE, b->f64 ? PROTO_F64 : 0, &i, sizeof(i), tail, n);
}

/* A textured quad mesh of id (two triangles, u v beyond 0 .. 1 for the wraps, w sometimes). */
static void put_textured_mesh(struct build *b, uint32_t id)
{
	struct proto_set_texture st = {id, below(b, PROTO_FILTER_COUNT), below(b, PROTO_WRAP_COUNT),
				       below(b, PROTO_WRAP_COUNT)};
	struct gen_mesh m = {.h = {4, 6, PROTO_VERTEX_UV, PROTO_TOPO_LIST, 4}};
	uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
	double z[4] = {0}, w[4];

	put(b, PROTO_SET_TEXTURE, 0, &st, sizeof(st), NULL, 0);
	if (chance(b, 0.5))
		m.h.attrs |= PROTO_VERTEX_W;
	convex_quad(b, b->pts);
	for (int i = 0; i < 4; i++)
		w[i] = log_between(b, 1e-3, 1e3);
	m.z = z, m.w = w, m.idx = idx;
	put_mesh(b, &m);
}

/*
 * Textures: a huge one (up to 16,384 a side, over the memory limit or
 * not, written in bands of a message each), many small ones (up to past
 * the 1,024 a client), or a memfd one; then up to 64 IMAGEs of them into
 * quads tiny, huge, over the layer or the layer's own rectangle, with any
 * filter (a trilinear minification builds mip levels), or textured
 * meshes; under any blend operator.
 */
static void textures(struct build *b)
{
	uint32_t kind = below(b, 3), n = 1, draws = count_between(b, 1, 64), damages = 0, id = 1;
	struct proto_set_blend blend = {below(b, PROTO_BLEND_COUNT)};
	struct proto_texture spare = {2, 4, 4, PROTO_TEXEL_A8};

	put(b, PROTO_SET_BLEND, 0, &blend, sizeof(blend), NULL, 0);
	if (kind != 1) {
		/* drawn when the big one does not fit (its refusal is a LIMIT; a draw of it would not be) */
		put(b, PROTO_TEXTURE, 0, &spare, sizeof(spare), NULL, 0);
		if ((kind == 0 ? big_texture(b, 1) : memfd_texture(b, 1, &damages)) > texture_room(b))
			id = 2;
		for (uint32_t i = 0; id == 1 && i < damages; i++)
			put(b, PROTO_TEXTURE_DAMAGE, 0, &damage_all, sizeof(damage_all), NULL, 0);
	} else {
		n = count_between(b, 1, 1100);
		for (uint32_t i = 1; i <= n; i++) {
			struct proto_texture t = {i, (uint32_t)log_between(b, 1, 64),
						  (uint32_t)log_between(b, 1, 64),
						  1 + below(b, PROTO_TEXEL_END - 1)};

			put(b, PROTO_TEXTURE, 0, &t, sizeof(t), NULL, 0);
		}
		n = n < 1024 ? n : 1024; /* those past the limit are refused: draw the others */
		say(b, ", %u textures", n);
	}
	for (uint32_t i = 0; i < draws; i++) {
		uint32_t t = kind == 1 ? texture_id(b, n) : id;

		if (chance(b, 0.8))
			put_image(b, t);
		else
			put_textured_mesh(b, t);
		if (kind == 2 && damages && id == 1 && chance(b, 0.5)) {
			struct proto_texture_rect r = {1, 0, 0, 0, 1, 1};

			put(b, PROTO_TEXTURE_DAMAGE, 0, &r, sizeof(r), NULL, 0);
		}
	}
	say(b, ", %u draws, blend %u%s", draws, blend.op, b->f64 ? " (f64)" : "");
}

static void (*const families[GEN_FAMILY_COUNT])(struct build *b) = {
	[GEN_STROKE_POLYLINE] = stroke_polyline,
	[GEN_STROKE_SEGMENTS] = stroke_segments,
	[GEN_LONG_SEGMENTS] = long_segments,
	[GEN_FLAT_POLYGON] = flat_polygon,
	[GEN_TALL_POLYGON] = tall_polygon,
	[GEN_HUGE_POLYGON] = huge_polygon,
	[GEN_TINY_POLYGON] = tiny_polygon,
	[GEN_MANY_CONTOURS] = many_contours,
	[GEN_POLYGONS_BATCH] = polygons_batch,
	[GEN_ZIGZAG] = zigzag,
	[GEN_MESH] = mesh,
	[GEN_TESSELLATE] = tessellate,
	[GEN_TEXTURE] = textures,
};

int gen_request(struct gen_request *r, uint64_t seed, uint64_t index, uint32_t width,
		uint32_t height)
{
	struct build b = {
		.rng = seed * 0x2545f4914f6cdd1du ^ index, .r = r, .w = width, .h = height};

	r->len = 0;
	r->messages = 0;
	r->what[0] = '\0';
	r->memfd_at = -1;
	b.pts = malloc(PROTO_MAX_POINTS * sizeof(*b.pts));
	b.counts = malloc(PROTO_MAX_CONTOURS * sizeof(*b.counts));
	if (!b.pts || !b.counts) {
		b.err = -ENOMEM;
		goto out;
	}
	rng_next(&b);
	r->family = below(&b, GEN_FAMILY_COUNT);
	say(&b, "%s", family_names[r->family]);
	put_state(&b);
	families[r->family](&b);
out:
	free(b.pts);
	free(b.counts);
	return b.err;
}

void gen_request_finish(struct gen_request *r)
{
	free(r->bytes);
	r->bytes = NULL;
	r->len = r->cap = 0;
}
