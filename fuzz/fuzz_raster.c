// SPDX-License-Identifier: MIT
/*
 * Fuzz target: the rasterizer fed hostile geometry. The input chooses a
 * small surface, a clip (possibly empty or off the surface), a style
 * (enums possibly out of range, the blend operator too, any line width
 * and miter limit) and one
 * call with points that are small pixel coordinates or raw doubles (huge,
 * tiny, NaN, Inf), up to thousands of them, degenerate ones included; or
 * (op bytes 250 and up) a polygon or polyline of up to 2^21 points made from
 * a seed: a jittered circle, one wound three times, a line or one point,
 * of any scale from 2^-100 to 2^99 px about any centre; strokes of them
 * at most 4 px wide and of 1,024 points (a
 * million segments shorter than the width overlap a million times and only
 * time the fuzzer out).
 * Op bytes 240 to 249 draw a triangle mesh of up to 512 vertices (any
 * attributes, topology and indices, sometimes out of range, with or without
 * a depth buffer) or tessellate a polygon. Op bytes 230 to 239 draw such a
 * mesh textured, or an image into a quad of any four corners, with a
 * texture of up to 8 x 8 texels (sometimes a bad one) and its mip levels,
 * any filter and wraps (sometimes out of range). Op bytes 220 to 229 fill
 * a polygon moving by a motion from the input (instants, placement, pivot
 * and poses, sometimes bad).
 * Properties from raster.h: the result is 0, -EINVAL or -ENOMEM; a failed
 * call draws nothing; NaN/Inf or a bad enum fails with -EINVAL; nothing
 * outside clip ∩ surface changes (guard columns of the stride included),
 * in the depth buffer neither; every pixel stays validly premultiplied;
 * the operator moves each pixel only the way its formula can (SRC_OVER
 * and MULTIPLY never lower alpha, ADD and SCREEN no channel, DST_OUT
 * raises none, SRC leaves each channel between the pixel's and the
 * colour's where the colour is the style's);
 * a tessellation's triangles are finite and of positive area; an image is
 * drawn when its quad is clearly convex with its corners in order and
 * refused when clearly not; a partial mip rebuild of unchanged texels
 * changes no level.
 */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "raster.h"

#define MAX_SIDE 64
#define GUARD 3		/* stride - width */
#define MAX_POINTS 4096 /* more only slows the search (tests/hostile/README.md) */
#define MAX_CONTOURS 8
#define MAX_GENERATED (1u << 21)
#define MAX_GENERATED_STROKE 1024u
#define MAX_MESH 512u

struct input {
	const uint8_t *p;
	size_t left;
	bool bad; /* a NaN, Inf or out-of-range enum was handed out */
	/* the last style's operator (RASTER_BLEND_COUNT: none, as for a clear) and colour */
	enum raster_blend blend;
	uint32_t argb;
	bool flat; /* the draw's colour is the style's */
};

static uint64_t take(struct input *in, size_t n)
{
	uint64_t v = 0;

	for (size_t i = 0; i < n && in->left; i++, in->left--)
		v |= (uint64_t)*in->p++ << (8 * i);
	return v;
}

/* A pixel coordinate near the surface in 1/64 px, or (tag >= 200) raw bits. */
static double take_coord(struct input *in)
{
	uint64_t tag = take(in, 1), bits;
	double v;

	if (tag < 200)
		return (double)(int16_t)take(in, 2) / 64.0;
	bits = take(in, 8);
	memcpy(&v, &bits, sizeof(v));
	in->bad |= !isfinite(v);
	return v;
}

static uint32_t take_enum(struct input *in, uint32_t count)
{
	uint32_t v = (uint32_t)take(in, 1);

	/* Mostly valid values, sometimes just past the end or far out. */
	if (v < 240)
		return v % count;
	in->bad = true;
	return v == 255 ? 0x7fffffffu : count + (v - 240);
}

static struct raster_style take_style(struct input *in, bool stroke)
{
	struct raster_style st = raster_style_default();

	st.color = (uint32_t)take(in, 4);
	st.aa = (enum raster_aa)take_enum(in, RASTER_AA_COUNT);
	st.rule = (enum raster_fill_rule)take_enum(in, RASTER_FILL_COUNT);
	st.seed = (uint32_t)take(in, 4);
	if (stroke) {
		st.cap = (enum raster_cap)take_enum(in, RASTER_CAP_COUNT);
		st.join = (enum raster_join)take_enum(in, RASTER_JOIN_COUNT);
		st.line_width = fabs(take_coord(in));
		st.miter_limit = 1 + fabs(take_coord(in));
	}
	/* last, so that the older corpus keeps its meaning up to here */
	st.blend = (enum raster_blend)take_enum(in, RASTER_BLEND_COUNT);
	in->blend = st.blend;
	in->argb = st.color;
	in->flat = true;
	return st;
}

static uint32_t pattern_pixel(uint32_t i)
{
	uint32_t h = i * 2654435761u, a = h >> 24;

	return a << 24 | ((h >> 16 & 0xff) * a / 255) << 16 | ((h >> 8 & 0xff) * a / 255) << 8 |
	       (h & 0xff) * a / 255;
}

static bool premultiplied(uint32_t p)
{
	uint32_t a = p >> 24;

	return (p >> 16 & 0xff) <= a && (p >> 8 & 0xff) <= a && (p & 0xff) <= a;
}

static bool in_rect(const struct raster_rect *r, int32_t x, int32_t y)
{
	return x >= r->x0 && x < r->x1 && y >= r->y0 && y < r->y1;
}

/* Channel k (0 blue .. 3 alpha) of p. */
static uint32_t chan(uint32_t p, int k)
{
	return p >> 8 * k & 255;
}

/* Whether a draw with the input's operator may have turned pixel d into r. */
static bool op_allows(const struct input *in, uint32_t d, uint32_t r)
{
	uint32_t a = in->argb >> 24;
	bool ok = true;

	for (int k = 0; k < 4; k++) {
		/* the colour premultiplied, correctly rounded as raster.h has it */
		uint32_t s = k == 3 ? a : (chan(in->argb, k) * a * 2 + 255) / 510;
		uint32_t dc = chan(d, k), rc = chan(r, k);

		switch (in->blend) {
		case RASTER_BLEND_SRC_OVER:
		case RASTER_BLEND_MULTIPLY:
			ok &= k < 3 || rc >= dc;
			break;
		case RASTER_BLEND_SRC:
			ok &= !in->flat || (rc >= (s < dc ? s : dc) && rc <= (s > dc ? s : dc));
			break;
		case RASTER_BLEND_ADD:
		case RASTER_BLEND_SCREEN:
			ok &= rc >= dc;
			break;
		case RASTER_BLEND_DST_OUT:
			ok &= rc <= dc;
			break;
		default:
			break;
		}
	}
	return ok;
}

/* Compare the surface after the call with the pattern it started as. */
static void check_surface(const struct raster_surface *s, const struct input *in, int ret)
{
	size_t n = (size_t)s->stride * (size_t)s->height;

	for (size_t i = 0; i < n; i++) {
		int32_t x = (int32_t)(i % (size_t)s->stride), y = (int32_t)(i / (size_t)s->stride);
		bool may_change = ret == 0 && x < s->width && in_rect(&s->clip, x, y);
		uint32_t was = pattern_pixel((uint32_t)i);

		FUZZ_ASSERT(may_change || s->pixels[i] == was);
		FUZZ_ASSERT(premultiplied(s->pixels[i]));
		FUZZ_ASSERT(op_allows(in, was, s->pixels[i]));
	}
}

static struct raster_point *take_points(struct input *in, uint32_t *n)
{
	struct raster_point *p;

	*n = (uint32_t)take(in, 2) % (MAX_POINTS + 1);
	p = calloc(*n ? *n : 1, sizeof(*p));
	for (uint32_t i = 0; p && i < *n; i++) {
		p[i].x = take_coord(in);
		p[i].y = take_coord(in);
	}
	return p;
}

static uint64_t xorshift(uint64_t *x)
{
	*x ^= *x << 13;
	*x ^= *x >> 7;
	*x ^= *x << 17;
	return *x;
}

/* Up to max points of one shape, scaled and placed by the input. */
static struct raster_point *generate_points(struct input *in, uint32_t max, uint32_t *n)
{
	uint32_t shape = (uint32_t)take(in, 1) % 4;
	double scale = ldexp(1.0, (int)(take(in, 1) % 200) - 100);
	bool bad = in->bad;
	double cx = take_coord(in), cy = take_coord(in);
	uint64_t seed = take(in, 8) | 1;
	struct raster_point *p;

	*n = (uint32_t)take(in, 3) % (max + 1);
	if (*n == 0) /* a NaN centre reaches no point */
		in->bad = bad;
	p = malloc((*n ? *n : 1) * sizeof(*p));
	for (uint32_t i = 0; p && i < *n; i++) {
		double t = 2 * M_PI * i / *n * (shape == 1 ? 3 : 1);
		double jitter = (double)(xorshift(&seed) % 1024) / 8192, r = scale * (1 + jitter);

		if (shape == 2)
			p[i] = (struct raster_point){cx + scale * i / *n, cy - 0.5 * scale * i / *n};
		else if (shape == 3)
			p[i] = (struct raster_point){cx + scale * jitter * 0x1p-40, cy};
		else
			p[i] = (struct raster_point){cx + r * cos(t), cy + r * sin(t)};
	}
	return p;
}

/* Split n points into contours; the last takes what the others leave. */
static uint32_t take_contours(struct input *in, uint32_t n, uint32_t *counts)
{
	uint32_t k = 1 + (uint32_t)take(in, 1) % MAX_CONTOURS, used = 0;

	for (uint32_t i = 0; i + 1 < k; i++) {
		counts[i] = (uint32_t)take(in, 2) % (n - used + 1);
		used += counts[i];
	}
	counts[k - 1] = n - used;
	return k;
}

/* op 0 fills, 1 strokes taken points; 2 fills, 3 strokes generated ones. */
static int draw_points(struct raster_ctx *ctx, struct raster_surface *s, struct input *in,
		       uint8_t op)
{
	uint32_t n, counts[MAX_CONTOURS], k;
	struct raster_style st = take_style(in, op & 1);
	struct raster_point *p;
	bool closed = take(in, 1) & 1;
	int ret;

	if (op < 2)
		p = take_points(in, &n);
	else
		p = generate_points(in, op == 2 ? MAX_GENERATED : MAX_GENERATED_STROKE, &n);
	if (op >= 2 && st.line_width > 4) /* a NaN width stays NaN: the call must refuse it */
		st.line_width = 4;
	op &= 1;
	if (!p)
		return -ENOMEM;
	if (op == 0) {
		k = take_contours(in, n, counts);
		ret = raster_fill_polygon(ctx, s, p, counts, k, &st);
	} else {
		ret = raster_stroke_polyline(ctx, s, p, n, closed, &st);
	}
	free(p);
	return ret;
}

/* A pose from the input: a scale not > 0, NaN or Inf is for the call to refuse. */
static struct raster_pose take_pose(struct input *in)
{
	struct raster_pose p;

	p.tx = take_coord(in);
	p.ty = take_coord(in);
	p.angle = take_coord(in);
	p.scale = take_coord(in);
	in->bad |= !(p.scale > 0);
	return p;
}

/*
 * A polygon of taken points moving by a motion from the input: 0 .. 16
 * instants, or one past the most (refused), any placement (one past the
 * last refused), any pivot and poses.
 */
static int draw_motion(struct raster_ctx *ctx, struct raster_surface *s, struct input *in)
{
	struct raster_style st = take_style(in, false);
	uint32_t v = (uint32_t)take(in, 1), n, counts[MAX_CONTOURS], k;
	struct raster_motion mo;
	struct raster_point *p;
	int ret;

	mo.samples = v >= 250 ? RASTER_MAX_TIME_SAMPLES + 1 : v % 17;
	mo.time = (enum raster_time)(take(in, 1) % (RASTER_TIME_COUNT + 1));
	mo.seed = (uint32_t)take(in, 4);
	in->bad |= mo.samples < 1 || mo.samples > RASTER_MAX_TIME_SAMPLES ||
		   mo.time >= RASTER_TIME_COUNT;
	mo.pivot.x = take_coord(in);
	mo.pivot.y = take_coord(in);
	mo.from = take_pose(in);
	mo.to = take_pose(in);
	p = take_points(in, &n);
	if (!p)
		return -ENOMEM;
	k = take_contours(in, n, counts);
	ret = raster_fill_polygon_motion(ctx, s, p, counts, k, &mo, &st);
	free(p);
	return ret;
}

/* A double from the input: a small pixel coordinate or raw bits, NaN and Inf included. */
static double take_raw(struct input *in)
{
	bool bad = in->bad;
	double v = take_coord(in);

	in->bad = bad;
	return v;
}

/*
 * A mesh from the input, flagging what raster_draw_mesh must refuse: an
 * attribute bit past RASTER_VERTEX_ALL, a topology out of range, a list
 * not of whole triangles, an index past the vertices, NaN or Inf in an
 * attribute the mesh carries, w <= 0.
 */
static void take_mesh(struct input *in, struct raster_mesh *m, struct raster_vertex *v,
		      uint32_t *idx)
{
	uint32_t nv = (uint32_t)take(in, 2) % (MAX_MESH + 1), ni = 0;
	uint32_t attrs = (uint32_t)take(in, 1) & 0x1f;
	uint32_t topo = take_enum(in, RASTER_TOPOLOGY_COUNT);
	bool indexed = take(in, 1) & 1;

	in->bad |= attrs > RASTER_VERTEX_ALL;
	for (uint32_t i = 0; i < nv; i++) {
		v[i] = (struct raster_vertex){take_raw(in), take_raw(in), 0, 1, 0, 0, 0};
		if (attrs & RASTER_VERTEX_Z)
			v[i].z = take_raw(in);
		if (attrs & RASTER_VERTEX_W)
			v[i].w = take_raw(in);
		if (attrs & RASTER_VERTEX_UV)
			v[i].u = take_raw(in), v[i].v = take_raw(in);
		v[i].color = (uint32_t)take(in, 4);
		in->bad |= !isfinite(v[i].x) || !isfinite(v[i].y) || !isfinite(v[i].z) ||
			   !(v[i].w > 0 && isfinite(v[i].w)) || !isfinite(v[i].u) || !isfinite(v[i].v);
	}
	if (indexed) {
		ni = (uint32_t)take(in, 2) % (2 * MAX_MESH + 1);
		for (uint32_t i = 0; i < ni; i++) {
			idx[i] = (uint32_t)take(in, 2) % (nv + 2);
			in->bad |= idx[i] >= nv;
		}
	}
	*m = (struct raster_mesh){v, nv, attrs, indexed ? idx : NULL, indexed ? ni : nv,
				  (enum raster_topology)topo, NULL};
	in->bad |= topo == RASTER_TRIANGLES && m->nindices % 3;
}

/*
 * Every triangle finite and turning the way raster.h says, (b - a) x (c - a)
 * > 0: in long double, so that products of coordinates near DBL_MAX do not
 * overflow, and wherever that sign can be told from its rounding (a sliver
 * from 1e265 to 1e178 px has a cross product below it).
 */
static void check_triangles(const struct raster_triangle *t, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		long double ux = (long double)t[i].b.x - t[i].a.x, uy = (long double)t[i].b.y - t[i].a.y;
		long double vx = (long double)t[i].c.x - t[i].a.x, vy = (long double)t[i].c.y - t[i].a.y;

		FUZZ_ASSERT(isfinite(t[i].a.x) && isfinite(t[i].a.y) && isfinite(t[i].b.x) &&
			    isfinite(t[i].b.y) && isfinite(t[i].c.x) && isfinite(t[i].c.y));
		long double cross = ux * vy - uy * vx, scale = fabsl(ux * vy) + fabsl(uy * vx);

		FUZZ_ASSERT(cross > 0 || fabsl(cross) <= 1e-15L * scale);
	}
}

/* A mesh (odd op) or a tessellation (even op); the depth buffer is checked like the surface. */
static int draw_mesh(struct raster_ctx *ctx, struct raster_surface *s, struct input *in,
		     uint8_t op)
{
	static struct raster_vertex v[MAX_MESH];
	static uint32_t idx[2 * MAX_MESH];
	size_t nz = (size_t)s->width * (size_t)s->height;
	float *z = malloc(nz * sizeof(*z));
	struct raster_depth depth = {z, s->width, s->height, s->width};
	struct raster_depth_test test;
	struct raster_style st;
	struct raster_mesh m;
	bool with_depth;
	int ret;

	if (!z)
		return -ENOMEM;
	if (!(op & 1)) {
		const struct raster_triangle *t;
		uint32_t n, counts[MAX_CONTOURS], k;
		struct raster_point *p = take_points(in, &n);
		enum raster_fill_rule rule = (enum raster_fill_rule)take_enum(in, RASTER_FILL_COUNT);
		size_t count = 0;

		free(z);
		if (!p)
			return -ENOMEM;
		k = take_contours(in, n, counts);
		ret = raster_tessellate(ctx, p, counts, k, rule, &t, &count);
		FUZZ_ASSERT(ret == 0 || ret == -EINVAL || ret == -ENOMEM || ret == -E2BIG);
		if (ret == 0)
			check_triangles(t, count);
		free(p);
		return ret == -E2BIG ? -ENOMEM : ret;
	}
	st = take_style(in, false);
	with_depth = take(in, 1) & 1;
	test = (struct raster_depth_test){RASTER_DEPTH_LESS, take(in, 1) & 1};
	if (with_depth) /* an out-of-range function only counts where a test is made */
		test.func = (enum raster_depth_func)take_enum(in, RASTER_DEPTH_FUNC_COUNT);
	for (size_t i = 0; i < nz; i++)
		z[i] = (float)(i % 7) / 7;
	take_mesh(in, &m, v, idx);
	in->flat = !(m.attrs & RASTER_VERTEX_COLOR);
	ret = raster_draw_mesh(ctx, s, &m, &st, with_depth ? &depth : NULL, &test);
	for (size_t i = 0; i < nz; i++) {
		int32_t x = (int32_t)(i % (size_t)s->width), y = (int32_t)(i / (size_t)s->width);

		FUZZ_ASSERT((ret == 0 && with_depth && in_rect(&s->clip, x, y)) ||
			    z[i] == (float)(i % 7) / 7);
	}
	free(z);
	return ret;
}

#define MAX_TEX_SIDE 8

/* A texture and its sampler from the input, flagging a bad one (raster_texture_check's). */
struct fuzz_tex {
	uint32_t px[MAX_TEX_SIDE * (MAX_TEX_SIDE + 2)];
	uint32_t mips[MAX_TEX_SIDE * MAX_TEX_SIDE], again[MAX_TEX_SIDE * MAX_TEX_SIDE];
	struct raster_texture t;
	struct raster_sampler s;
};

static void take_texture(struct input *in, struct fuzz_tex *ft)
{
	int32_t w = 1 + (int32_t)(take(in, 1) % MAX_TEX_SIDE), h = 1 + (int32_t)(take(in, 1) % MAX_TEX_SIDE);
	int32_t stride = w + (int32_t)(take(in, 1) % 3);
	uint32_t seed = (uint32_t)take(in, 4), flags = (uint32_t)take(in, 1);
	bool opaque = flags & 1;
	size_t bytes;

	for (int32_t i = 0; i < stride * h; i++)
		ft->px[i] = opaque ? pattern_pixel((uint32_t)i ^ seed) | 0xff000000u
				   : pattern_pixel((uint32_t)i * (seed | 1));
	ft->t = (struct raster_texture){ft->px, w, h, stride, NULL, opaque};
	bytes = raster_mipmap_bytes(w, h);
	if (flags & 2) {
		struct raster_rect d = {(int8_t)take(in, 1), (int8_t)take(in, 1), (int8_t)take(in, 1),
					(int8_t)take(in, 1)};

		FUZZ_ASSERT(raster_mipmap_build(&ft->t, ft->mips, NULL) == 0);
		memcpy(ft->again, ft->mips, bytes);
		FUZZ_ASSERT(raster_mipmap_build(&ft->t, ft->again, &d) == 0);
		FUZZ_ASSERT(!memcmp(ft->again, ft->mips, bytes));
		for (size_t i = 0; i < bytes / 4; i++)
			FUZZ_ASSERT(premultiplied(ft->mips[i]) && (!opaque || ft->mips[i] >> 24 == 255));
		ft->t.mipmaps = ft->mips;
	}
	if (flags >= 240) { /* a bad description */
		in->bad = true;
		if (flags & 4)
			ft->t.pixels = NULL;
		else if (flags & 8)
			ft->t.stride = w - 1;
		else
			ft->t.width = flags & 16 ? 0 : RASTER_MAX_DIM + 1;
	}
	ft->s = (struct raster_sampler){&ft->t, (enum raster_filter)take_enum(in, RASTER_FILTER_COUNT),
					(enum raster_wrap)take_enum(in, RASTER_WRAP_COUNT),
					(enum raster_wrap)take_enum(in, RASTER_WRAP_COUNT)};
}

/*
 * Whether quad q is clearly convex with its corners in order (1), clearly
 * not (-1), or too near the border to tell from double's rounding (0): the
 * turns at its corners, in long double, against the square of its size.
 */
static int quad_verdict(const struct raster_point q[4])
{
	long double turn[4], size = 0;
	int pos = 0, neg = 0;

	for (int i = 0; i < 4; i++) {
		const struct raster_point *a = &q[i], *b = &q[(i + 1) & 3], *c = &q[(i + 2) & 3];
		long double ux = (long double)b->x - a->x, uy = (long double)b->y - a->y;
		long double vx = (long double)c->x - b->x, vy = (long double)c->y - b->y;

		turn[i] = ux * vy - uy * vx;
		size = fmaxl(size, fmaxl(fabsl(ux), fabsl(uy)));
	}
	for (int i = 0; i < 4; i++) {
		pos += turn[i] > 1e-6L * size * size;
		neg += turn[i] < -1e-6L * size * size;
	}
	if (pos == 4 || neg == 4)
		return 1;
	return pos && neg ? -1 : 0;
}

/* A textured mesh (odd op) or an image. */
static int draw_textured(struct raster_ctx *ctx, struct raster_surface *s, struct input *in,
			 uint8_t op)
{
	static struct raster_vertex v[MAX_MESH];
	static uint32_t idx[2 * MAX_MESH];
	static struct fuzz_tex ft;
	struct raster_style st = take_style(in, false);
	struct raster_point q[4];
	struct raster_mesh m;
	int ret;

	in->flat = false; /* the colour is the texels' */
	take_texture(in, &ft);
	if (op & 1) {
		take_mesh(in, &m, v, idx);
		in->bad |= !(m.attrs & RASTER_VERTEX_UV);
		m.sampler = &ft.s;
		return raster_draw_mesh(ctx, s, &m, &st, NULL, NULL);
	}
	for (int i = 0; i < 4; i++) {
		q[i].x = take_coord(in);
		q[i].y = take_coord(in);
	}
	ret = raster_draw_image(ctx, s, &ft.s, q, &st);
	if (!in->bad) {
		int verdict = quad_verdict(q);

		FUZZ_ASSERT(verdict != 1 || ret == 0 || ret == -ENOMEM);
		FUZZ_ASSERT(verdict != -1 || ret == -EINVAL);
	}
	return ret;
}

static int draw_one(struct raster_ctx *ctx, struct raster_surface *s, struct input *in)
{
	uint8_t byte = (uint8_t)take(in, 1), op = byte % 5;
	struct raster_style st;
	struct raster_point a, b;
	double w, h;

	if (byte >= 250)
		return draw_points(ctx, s, in, 2 + (byte & 1));
	if (byte >= 240)
		return draw_mesh(ctx, s, in, byte);
	if (byte >= 230)
		return draw_textured(ctx, s, in, byte);
	if (byte >= 220)
		return draw_motion(ctx, s, in);
	if (op < 2)
		return draw_points(ctx, s, in, op);
	if (op == 4) {
		struct raster_rect r = {(int16_t)take(in, 2), (int16_t)take(in, 2),
					(int16_t)take(in, 2), (int16_t)take(in, 2)};

		return raster_clear(s, (take(in, 1) & 1) ? &r : NULL, (uint32_t)take(in, 4));
	}
	st = take_style(in, op == 2);
	a = (struct raster_point){take_coord(in), take_coord(in)};
	if (op == 3) {
		w = take_coord(in);
		h = take_coord(in);
		return raster_fill_rect(ctx, s, a.x, a.y, w, h, &st);
	}
	b = (struct raster_point){take_coord(in), take_coord(in)};
	return raster_draw_line(ctx, s, a, b, &st);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct input in = {data, size, false, RASTER_BLEND_COUNT, 0, false};
	struct raster_surface s = {0};
	struct raster_ctx *ctx = raster_ctx_create();
	int ret;

	s.width = 1 + (int32_t)(take(&in, 1) % MAX_SIDE);
	s.height = 1 + (int32_t)(take(&in, 1) % MAX_SIDE);
	s.stride = s.width + GUARD;
	s.clip = (struct raster_rect){(int8_t)take(&in, 1), (int8_t)take(&in, 1),
				      (int8_t)take(&in, 1), (int8_t)take(&in, 1)};
	s.pixels = malloc((size_t)s.stride * (size_t)s.height * 4);
	if (!ctx || !s.pixels)
		goto out;
	for (size_t i = 0; i < (size_t)s.stride * (size_t)s.height; i++)
		s.pixels[i] = pattern_pixel((uint32_t)i);
	ret = draw_one(ctx, &s, &in);
	FUZZ_ASSERT(ret == 0 || ret == -EINVAL || ret == -ENOMEM);
	FUZZ_ASSERT(!in.bad || ret == -EINVAL);
	check_surface(&s, &in, ret);
out:
	free(s.pixels);
	raster_ctx_destroy(ctx);
	return 0;
}
