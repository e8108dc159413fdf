/* SPDX-License-Identifier: MIT */
/*
 * raster_draw_mesh: a triangle mesh drawn as one shape.
 *
 * Every input is checked first. The triangles that reach the clip box are
 * set up (mesh_tri.c) and the box is cut into strips of rows, few enough
 * that a strip's scratch (about STRIP_BYTES, whatever the surface) stays
 * in cache; each triangle is binned to the strips its rows touch, so the
 * work is the triangles' and the pixels' and each strip only sees its own.
 *
 * With antialiasing, each strip's coverage is the union of its triangles,
 * filled by the polygon fill of the aa mode into a zeroed ARGB32 mask as
 * opaque white: the mask's alpha is then exactly what raster_fill_polygon
 * gives the mesh's outline. The outline is found by cancelling the edges
 * that triangles share (mesh_ring.c); the supersampling fills sample only
 * the strip's rows of outlines clamped to the clip's columns and the
 * surface's rows, as one fill of the outline would, whatever rows the clip
 * and the strips cut (so a mesh drawn in bands is the mesh drawn at once,
 * sample for sample), and the exact fill gets the outline clamped to the
 * strip (which moves the pieces it cuts by at most 1/2048 px). The
 * passes of mesh_pass.c then find each pixel's owner and blend it once.
 *
 * All scratch (the triangles, the strips' outlines, the fill's and the
 * passes' buffers) is reserved before the first pixel is drawn, so that
 * -ENOMEM and -E2BIG leave the surface and the depth buffer untouched: the
 * strips' outlines are built and clipped once, ahead, and kept.
 */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "blend.h"
#include "mesh.h"

/* About how much scratch a strip's pixels use, for its height. */
#define STRIP_BYTES (2u << 20)

/* Where a strip's outline is kept in ctx->mesh_rings, and its bounds. */
struct strip_rings {
	size_t counts, pts, border;	/* byte offsets */
	uint32_t ncontours, npts;
	struct fix_point min, max;
};

static uint32_t index_at(const struct raster_mesh *mesh, uint32_t i)
{
	return mesh->indices ? mesh->indices[i] : i;
}

static uint32_t tri_count(const struct raster_mesh *mesh)
{
	if (mesh->topology == RASTER_TRIANGLES)
		return mesh->nindices / 3;
	return mesh->nindices >= 3 ? mesh->nindices - 2 : 0;
}

static void tri_vertices(const struct raster_mesh *mesh, uint32_t j, uint32_t v[3])
{
	switch (mesh->topology) {
	case RASTER_TRIANGLES:
		for (uint32_t k = 0; k < 3; k++)
			v[k] = index_at(mesh, 3 * j + k);
		break;
	case RASTER_TRIANGLE_STRIP:
		for (uint32_t k = 0; k < 3; k++)
			v[k] = index_at(mesh, j + k);
		break;
	default:
		v[0] = index_at(mesh, 0);
		v[1] = index_at(mesh, j + 1);
		v[2] = index_at(mesh, j + 2);
		break;
	}
}

static int check_vertices(const struct raster_mesh *mesh)
{
	uint32_t a = mesh->attrs;

	for (uint32_t i = 0; i < mesh->nvertices; i++) {
		const struct raster_vertex *v = &mesh->vertices[i];

		if (!isfinite(v->x) || !isfinite(v->y))
			return -EINVAL;
		if ((a & RASTER_VERTEX_Z) && !isfinite(v->z))
			return -EINVAL;
		if ((a & RASTER_VERTEX_W) && !(isfinite(v->w) && v->w > 0))
			return -EINVAL;
		if ((a & RASTER_VERTEX_UV) && !(isfinite(v->u) && isfinite(v->v)))
			return -EINVAL;
	}
	return 0;
}

static int check(const struct raster_ctx *ctx, const struct raster_surface *s,
		 const struct raster_mesh *mesh, const struct raster_style *style,
		 const struct raster_depth *depth, const struct raster_depth_test *test)
{
	int err = raster_style_check(style);

	if (err)
		return err;
	if (!ctx || !mesh)
		return -EINVAL;
	err = raster_surface_check(s);
	if (err)
		return err;
	if ((mesh->attrs & ~RASTER_VERTEX_ALL) || (unsigned)mesh->topology >= RASTER_TOPOLOGY_COUNT)
		return -EINVAL;
	if (mesh->topology == RASTER_TRIANGLES && mesh->nindices % 3)
		return -EINVAL;
	if (mesh->nvertices && !mesh->vertices)
		return -EINVAL;
	if (mesh->indices) {
		for (uint32_t i = 0; i < mesh->nindices; i++)
			if (mesh->indices[i] >= mesh->nvertices)
				return -EINVAL;
	} else if (mesh->nindices > mesh->nvertices) {
		return -EINVAL;
	}
	if (mesh->sampler &&
	    (!(mesh->attrs & RASTER_VERTEX_UV) || tex_sampler_check(mesh->sampler)))
		return -EINVAL;
	err = check_vertices(mesh);
	if (err)
		return err;
	if (depth) {
		if (!test || (unsigned)test->func >= RASTER_DEPTH_FUNC_COUNT)
			return -EINVAL;
		err = depth_check(depth);
		if (err)
			return err;
		if (depth->width != s->width || depth->height != s->height)
			return -EINVAL;
	}
	return 0;
}

/*
 * The box cut down to the rows and columns the triangles touch, so that a
 * small mesh on a large surface gets strips (and scratch) of its own size.
 */
static void shrink_box(struct mesh *m)
{
	struct raster_rect reach = {INT32_MAX, INT32_MAX, INT32_MIN, INT32_MIN};

	for (uint32_t i = 0; i < m->ntri; i++) {
		const struct mesh_tri *t = &m->tri[i];

		reach = raster_rect_union(reach, (struct raster_rect){t->col0, t->row0, t->col1,
								      t->row1});
	}
	m->box = raster_rect_intersect(m->box, reach);
}

/* Sets up the triangles that reach the box; returns how many, or an error. */
static int64_t setup(struct raster_ctx *ctx, struct mesh *m, const struct raster_mesh *mesh)
{
	uint32_t total = tri_count(mesh), nclip = 0, npool = 0, n = 0, v[3];

	for (uint32_t j = 0; j < total; j++) {
		tri_vertices(mesh, j, v);
		nclip += !mesh_tri_inside(m, v);
	}

	size_t bytes = (size_t)total * sizeof(struct mesh_tri) +
		       (size_t)nclip * MESH_POLY_MAX * sizeof(struct fix_point);

	if (raster_buf_reserve(&ctx->mesh_tris, bytes ? bytes : 1))
		return raster_mem_error(&ctx->mem);
	m->tri = ctx->mesh_tris.data;

	struct fix_point *pool = (struct fix_point *)(m->tri + total);

	for (uint32_t j = 0; j < total; j++) {
		tri_vertices(mesh, j, v);
		n += mesh_tri_setup(m, v, &m->tri[n], pool, &npool);
	}
	m->pool = pool;
	m->ntri = n;
	shrink_box(m);
	return n;
}

/* The strips' layout: rows per strip, from the bytes a row of scratch takes. */
static int32_t strip_rows(const struct mesh *m)
{
	size_t w = (size_t)(m->box.x1 - m->box.x0), row = 2 * sizeof(int32_t);

	row += w * sizeof(uint32_t);
	if (m->aa != RASTER_AA_NONE)
		row += (size_t)m->box.x1 * sizeof(uint32_t) + w * sizeof(float);
	if (m->refine)
		row += w * MESH_CAND * sizeof(uint32_t);

	size_t h = STRIP_BYTES / row;
	int32_t boxh = m->box.y1 - m->box.y0;

	return h < 1 ? 1 : h > (size_t)boxh ? boxh : (int32_t)h;
}

/* Bins, active lists and the strips' outlines, in ctx->mesh_order. */
struct bins {
	uint32_t *order, *starts, *act;
	struct strip_rings *rings;
	uint32_t nact, nstrips, most;	/* most: the longest active list */
	int32_t rows;
};

static int bin(struct raster_ctx *ctx, const struct mesh *m, struct bins *b)
{
	int32_t boxh = m->box.y1 - m->box.y0;
	size_t ns = (size_t)((boxh + b->rows - 1) / b->rows);
	size_t bytes = (2 * (size_t)m->ntri + ns + 1) * sizeof(uint32_t);

	bytes = (bytes + 7) & ~(size_t)7;
	if (raster_buf_reserve(&ctx->mesh_order, bytes + ns * sizeof(struct strip_rings)))
		return raster_mem_error(&ctx->mem);
	b->nstrips = (uint32_t)ns;
	b->order = ctx->mesh_order.data;
	b->starts = b->order + m->ntri;
	b->act = b->starts + ns + 1;
	b->rings = (struct strip_rings *)((char *)ctx->mesh_order.data + bytes);
	memset(b->starts, 0, (ns + 1) * sizeof(uint32_t));
	for (uint32_t i = 0; i < m->ntri; i++)
		b->starts[(m->tri[i].row0 - m->box.y0) / b->rows + 1]++;
	for (size_t s = 0; s < ns; s++)
		b->starts[s + 1] += b->starts[s];
	for (uint32_t i = 0; i < m->ntri; i++)
		b->order[b->starts[(m->tri[i].row0 - m->box.y0) / b->rows]++] = i;
	for (size_t s = ns; s > 0; s--)
		b->starts[s] = b->starts[s - 1];
	b->starts[0] = 0;

	/* the active lists' lengths: triangles starting by a strip less those ended before it */
	uint32_t *ends = (uint32_t *)b->rings;	/* scratch until the outlines are made */
	uint32_t live = 0;

	memset(ends, 0, (ns + 1) * sizeof(uint32_t));
	for (uint32_t i = 0; i < m->ntri; i++)
		ends[(m->tri[i].row1 - 1 - m->box.y0) / b->rows + 1]++;
	b->most = 0;
	for (size_t s = 0; s < ns; s++) {
		live += b->starts[s + 1] - b->starts[s];
		live -= ends[s];
		b->most = live > b->most ? live : b->most;
	}
	b->nact = 0;
	return 0;
}

/*
 * The active list for strip s from rows y0 on: those of the last that
 * reach y0, merged in order with those starting in s (both ascending).
 */
static void advance(const struct mesh *m, struct bins *b, uint32_t s, int32_t y0)
{
	uint32_t keep = 0, k0 = b->starts[s], k = b->starts[s + 1] - k0;
	uint32_t *act = b->act;

	for (uint32_t i = 0; i < b->nact; i++)
		if (m->tri[act[i]].row1 > y0)
			act[keep++] = act[i];

	uint32_t i = keep, j = k, out = keep + k;

	while (j > 0) {
		if (i > 0 && act[i - 1] > b->order[k0 + j - 1])
			act[--out] = act[--i];
		else
			act[--out] = b->order[k0 + --j];
	}
	b->nact = keep + k;
}

/* The fill's sizes for the largest strip outline. */
struct fill_need {
	uint32_t npts;
	int32_t pitch, rows;
};

/*
 * Builds, clips and keeps the outline of every strip's triangles; notes
 * the largest for the fill. Supersampled masks get outlines clamped to
 * the clip's columns and the surface's rows (the fill samples a strip's
 * rows of them), exact ones outlines clamped to the strip.
 */
static int outlines(struct raster_ctx *ctx, const struct mesh *m, struct bins *b,
		    struct fill_need *need)
{
	bool exact = m->aa == RASTER_AA_EXACT;
	int32_t shift = exact ? CELL_SHIFT : FIX_SHIFT, one = 1 << shift;
	size_t used = 0;
	int err;

	*need = (struct fill_need){ 0, 0, 0 };
	for (uint32_t s = 0; s < b->nstrips; s++) {
		int32_t y0 = m->box.y0 + (int32_t)s * b->rows, y1 = y0 + b->rows;
		struct strip_rings *sr = &b->rings[s];

		y1 = y1 < m->box.y1 ? y1 : m->box.y1;
		advance(m, b, s, y0);
		*sr = (struct strip_rings){ 0 };
		if (!b->nact)
			continue;
		size_t bb = ((size_t)b->nact + 7) & ~(size_t)7;

		if (raster_buf_reserve(&ctx->mesh_work, mesh_ring_bytes(b->nact)) ||
		    raster_buf_reserve(&ctx->mesh_rings, used + bb))
			return raster_mem_error(&ctx->mem);

		const struct raster_point *pts;
		const uint32_t *counts;
		uint32_t nr;
		struct raster_rect box = m->box;
		struct rings r;

		mesh_ring_build(ctx->mesh_work.data, m, b->act, b->nact, &pts, &counts, &nr,
				(uint8_t *)ctx->mesh_rings.data + used);
		box.y0 = exact ? y0 : 0;
		box.y1 = exact ? y1 : m->height;
		err = clip_rings_fixed(ctx, pts, counts, nr, box, false, shift, &r);
		if (err)
			return err;
		if (!r.ncontours)
			continue;

		size_t cb = ((size_t)r.ncontours * sizeof(uint32_t) + 7) & ~(size_t)7;
		size_t pb = (size_t)r.npts * sizeof(struct fix_point);

		if (raster_buf_reserve(&ctx->mesh_rings, used + bb + cb + pb))
			return raster_mem_error(&ctx->mem);
		memcpy((char *)ctx->mesh_rings.data + used + bb, r.counts,
		       r.ncontours * sizeof(uint32_t));
		memcpy((char *)ctx->mesh_rings.data + used + bb + cb, r.pts, pb);
		*sr = (struct strip_rings){ used + bb, used + bb + cb, used, r.ncontours, r.npts,
					    r.min, r.max };
		used += bb + cb + pb;

		int32_t pitch = (r.max.x >> shift) - (r.min.x >> shift) + 1;
		int32_t rows = exact ? ((r.max.y + one - 1) >> shift) - (r.min.y >> shift) : y1 - y0;

		need->npts = r.npts > need->npts ? r.npts : need->npts;
		need->pitch = pitch > need->pitch ? pitch : need->pitch;
		need->rows = rows > need->rows ? rows : need->rows;
	}
	b->nact = 0;
	if (!need->npts)
		return 0;
	if (exact)
		return fill_exact_reserve(ctx, need->npts, need->pitch, need->rows);
	return fill_super_reserve(ctx, need->npts, need->rows, m->box.x1);
}

/* The strips' pixel scratch, reserved for strips of b->rows rows. */
static int reserve_strips(struct raster_ctx *ctx, const struct mesh *m, const struct bins *b)
{
	size_t w = (size_t)(m->box.x1 - m->box.x0), h = (size_t)b->rows;
	size_t own = h * w * (1 + (m->refine ? MESH_CAND : 0)) * sizeof(uint32_t);
	size_t work = ((2 * h * sizeof(int32_t) + 15) & ~(size_t)15) +
		      (size_t)b->most * sizeof(struct mesh_stri);

	if (m->tex)
		work += (size_t)b->most * sizeof(struct mesh_ttri);
	if (m->aa != RASTER_AA_NONE) {
		work += h * w * sizeof(float);
		if (raster_buf_reserve_zeroed(&ctx->mesh_mask,
					      h * (size_t)m->box.x1 * sizeof(uint32_t)))
			return raster_mem_error(&ctx->mem);
	}
	if (raster_buf_reserve_zeroed(&ctx->mesh_owner, own) ||
	    raster_buf_reserve(&ctx->mesh_work, work))
		return raster_mem_error(&ctx->mem);
	return 0;
}

/* The strip's coverage: its outline filled as opaque white into the zeroed mask. */
static void fill_mask(struct raster_ctx *ctx, const struct mesh *m, const struct strip *st,
		      const struct strip_rings *sr, uint32_t seed)
{
	bool exact = m->aa == RASTER_AA_EXACT;
	struct raster_surface ms = {
		.pixels = st->mask, .width = m->box.x1, .height = st->y1, .stride = st->mstride,
		.clip = { m->box.x0, st->y0, m->box.x1, st->y1 },
	};
	struct paint p = { .s = &ms, .color = 0xffffffffu, .op = RASTER_BLEND_SRC_OVER,
			   .evenodd = false, .row0 = st->y0 };
	struct raster_rect box = { m->box.x0, exact ? st->y0 : 0, m->box.x1,
				   exact ? st->y1 : m->height };

	struct rings r = {
		.pts = (const struct fix_point *)((const char *)ctx->mesh_rings.data + sr->pts),
		.counts = (const uint32_t *)((const char *)ctx->mesh_rings.data + sr->counts),
		.ncontours = sr->ncontours, .npts = sr->npts,
		.shift = exact ? CELL_SHIFT : FIX_SHIFT, .box = box, .min = sr->min, .max = sr->max,
	};

	/* scratch is reserved: neither fill can fail */
	if (exact)
		fill_exact(ctx, &r, &p);
	else
		fill_super_rows(ctx, &r, &p, m->aa, seed, st->y0, st->y1);
}

/* Zeroes the mask where the fill may have written: the outline's columns. */
static void clear_mask(const struct mesh *m, const struct strip *st, const struct strip_rings *sr)
{
	int32_t shift = m->aa == RASTER_AA_EXACT ? CELL_SHIFT : FIX_SHIFT;
	int32_t x0 = sr->min.x >> shift, x1 = (sr->max.x >> shift) + 1;

	x0 = x0 > m->box.x0 ? x0 : m->box.x0;
	x1 = x1 < m->box.x1 ? x1 : m->box.x1;
	if (x0 >= x1)
		return;
	for (int32_t y = st->y0; y < st->y1; y++)
		memset(st->mask + (size_t)(y - st->y0) * (size_t)st->mstride + x0, 0,
		       (size_t)(x1 - x0) * sizeof(uint32_t));
}

static void draw_strips(struct raster_ctx *ctx, const struct mesh *m, struct bins *b,
			struct raster_surface *s, uint32_t seed)
{
	bool aa = m->aa != RASTER_AA_NONE;
	int32_t w = m->box.x1 - m->box.x0;
	size_t h = (size_t)b->rows;
	struct strip st = {
		.mask = ctx->mesh_mask.data, .mstride = m->box.x1,
		.own = ctx->mesh_owner.data, .w = w,
		.lo = ctx->mesh_work.data,
	};

	st.hi = st.lo + h;
	st.tri = (struct mesh_stri *)((char *)ctx->mesh_work.data +
				      ((2 * h * sizeof(int32_t) + 15) & ~(size_t)15));
	st.ttri = (struct mesh_ttri *)(st.tri + b->most);
	st.best = (float *)(st.ttri + (m->tex ? b->most : 0));
	st.cand = st.own + h * (size_t)w;
	b->nact = 0;
	for (uint32_t s_i = 0; s_i < b->nstrips; s_i++) {
		const struct strip_rings *sr = &b->rings[s_i];

		st.y0 = m->box.y0 + (int32_t)s_i * b->rows;
		st.y1 = st.y0 + b->rows < m->box.y1 ? st.y0 + b->rows : m->box.y1;
		advance(m, b, s_i, st.y0);
		if (!b->nact)
			continue;
		st.act = b->act;
		st.nact = b->nact;
		for (int32_t i = 0; i < st.y1 - st.y0; i++)
			st.lo[i] = INT32_MAX, st.hi[i] = INT32_MIN;
		mesh_strip_setup(m, &st);
		if (aa && sr->ncontours) {
			st.border = (const uint8_t *)ctx->mesh_rings.data + sr->border;
			fill_mask(ctx, m, &st, sr, seed);
		}
		mesh_owner_pass(m, &st);
		if (aa && sr->ncontours)
			mesh_touch_pass(m, &st);
		mesh_shade_pass(m, &st, s);
		if (aa && sr->ncontours)
			clear_mask(m, &st, sr);
	}
}

int mesh_draw(struct raster_ctx *ctx, struct raster_surface *s, const struct raster_mesh *mesh,
	      const struct raster_style *style, struct raster_depth *depth,
	      const struct raster_depth_test *test)
{
	int err = check(ctx, s, mesh, style, depth, test);

	if (err)
		return err;

	struct tex tex;
	struct mesh m = {
		.vx = mesh->vertices, .attrs = mesh->attrs, .box = raster_surface_box(s),
		.width = s->width, .height = s->height, .aa = style->aa, .color = style->color,
		.depth = depth, .blend = style->blend, .tex = mesh->sampler ? &tex : NULL,
	};
	bool visible = (mesh->attrs & RASTER_VERTEX_COLOR) ||
		       blend_visible(style->color, style->blend);

	if (depth) {
		m.func = test->func;
		m.write = test->write;
	}
	if (mesh->sampler)
		tex_init(&tex, mesh->sampler);
	m.refine = m.aa == RASTER_AA_ADAPTIVE && (mesh->attrs & RASTER_VERTEX_COLOR);
	if (raster_rect_empty(m.box) || !tri_count(mesh) || !(visible || (depth && m.write)))
		return 0;
	if (tri_count(mesh) > MESH_MAX_TRIS)
		return -E2BIG;

	int64_t n = setup(ctx, &m, mesh);

	if (n <= 0)
		return (int)n;

	struct bins b = { .rows = strip_rows(&m) };
	struct fill_need need;

	err = bin(ctx, &m, &b);
	if (!err && m.aa != RASTER_AA_NONE)
		err = outlines(ctx, &m, &b, &need);
	if (!err)
		err = reserve_strips(ctx, &m, &b);
	if (err)
		return err;
	draw_strips(ctx, &m, &b, s, style->seed);
	return 0;
}
