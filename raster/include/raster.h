/* SPDX-License-Identifier: MIT */
/*
 * rasterd's rasterizer: pure functions over a pixel surface.
 *
 * No I/O, no globals, no allocation in per-pixel loops. Scratch memory lives
 * in a struct raster_ctx that the caller creates once and reuses; it grows as
 * needed between calls and is never touched per pixel.
 *
 * Conventions:
 *  - Coordinates are double, in pixels, origin top-left; pixel (x, y) is the
 *    square [x, x+1) x [y, y+1) and its centre is (x + 0.5, y + 0.5).
 *  - Colours passed in are 0xAARRGGBB, NOT premultiplied. Surfaces hold
 *    premultiplied ARGB32 (the same byte order as the host's uint32_t).
 *  - Every drawing call clips to surface->clip intersected with the surface.
 *  - Drawing calls return 0 or a negative errno: -EINVAL for NaN/Inf input or
 *    an enum out of range (nothing is drawn then), -ENOMEM when scratch could
 *    not grow, -E2BIG when it would pass the context's limit (nothing is
 *    drawn then either).
 */
#ifndef RASTER_H
#define RASTER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rect.h"

/*
 * Largest surface side the rasterizer accepts. Geometry is clipped in
 * double first, then snapped to 24.8 fixed point (22.10, the 1/1024-px
 * cells, for exact AA): clipped coordinates are at most 2^14 px, 2^22 in
 * 24.8 and 2^24 in 22.10, so a difference of two fits 32 bits and a
 * product of two differences 64 bits, whatever the input's magnitude.
 */
#define RASTER_MAX_DIM 16384

struct raster_target;

/*
 * A premultiplied ARGB32 pixel surface. The caller owns pixels. target
 * NULL: draws write the pixels alone; otherwise they are also tested
 * against, and write, the stencil and mask buffers target names (see
 * "Stencil, masks and colour writes" below).
 */
struct raster_surface {
	uint32_t *pixels;
	int32_t width, height;	/* 1 .. RASTER_MAX_DIM */
	int32_t stride;		/* in pixels (uint32_t), >= width */
	struct raster_rect clip;	/* drawing is limited to clip ∩ surface */
	struct raster_target *target;
};

struct raster_point {
	double x, y;
};

/* A point of whole pixels, for raster_draw_lines16 and raster_fill_polygon16(s). */
struct raster_point16 {
	int16_t x, y;
};

enum raster_aa {
	RASTER_AA_NONE,		/* pixel-centre sampling, top-left rule */
	RASTER_AA_EXACT,	/* exact area coverage (the default) */
	RASTER_AA_GRID2,	/* regular k x k supersampling, box filter */
	RASTER_AA_GRID4,
	RASTER_AA_GRID8,
	RASTER_AA_GRID16,
	RASTER_AA_JITTER,	/* stratified 4 x 4, one jittered sample per cell */
	RASTER_AA_STOCHASTIC,	/* 16 uniformly random samples per pixel */
	RASTER_AA_ADAPTIVE,	/* 2 x 2 coarse, refined to 8 x 8 where samples disagree */
	RASTER_AA_COUNT
};

enum raster_fill_rule {
	RASTER_FILL_NONZERO,
	RASTER_FILL_EVEN_ODD,
	RASTER_FILL_COUNT
};

enum raster_cap {
	RASTER_CAP_BUTT,
	RASTER_CAP_ROUND,
	RASTER_CAP_SQUARE,
	RASTER_CAP_COUNT
};

enum raster_join {
	RASTER_JOIN_MITER,
	RASTER_JOIN_ROUND,
	RASTER_JOIN_BEVEL,
	RASTER_JOIN_COUNT
};

/*
 * How raster_fill_polygon turns a polygon into pixels. The tessellating
 * method sweeps the polygon into raster_tessellate's trapezoids and fills
 * each between its two edges; its pixels are the scanline method's in the
 * aliased and every supersampling mode (the same seed), and within 1/255
 * of them in the exact mode, except in pixels where so many edges meet
 * that the scanline method keeps their summed coverage: there it is exact.
 */
enum raster_fill_method {
	RASTER_METHOD_SCANLINE,	  /* edge table and active edges (the default) */
	RASTER_METHOD_TESSELLATE, /* trapezoids of the sweep, each filled between its edges */
	RASTER_METHOD_COUNT
};

/*
 * How a draw's pixels combine with the surface, all premultiplied. With s
 * the draw's colour at a pixel (its texel, modulated by the vertex colour,
 * for a textured mesh or an image), c its coverage there (0 .. 1), s' = c s
 * (every channel, alpha too), d the surface's pixel and a_x the alpha of x:
 *   SRC_OVER  d = s' + d (1 - a_s')           (the default)
 *   SRC       d = s' + d (1 - c)              (replace, blended at the edge)
 *   ADD       d = min(1, s' + d)
 *   MULTIPLY  d = s' d + s' (1 - a_d) + d (1 - a_s')
 *   SCREEN    d = s' + d - s' d
 *   DST_OUT   d = d (1 - a_s')                (erase where the draw covers)
 * per channel, the alpha channel by the same formula, each within 1/255 of
 * the double-precision result (SRC_OVER at partial coverage within 1.5/255:
 * it rounds s' to whole 1/255 first). Every operator but SRC is linear in
 * s', so coverage weighs the operator's result against d exactly as SRC's
 * lerp does. Each pixel of a draw is combined once (a mesh, a polygon, a stroke
 * are each one shape), except the pixels where an aliased polyline's
 * segments meet, which each of them sets.
 */
enum raster_blend {
	RASTER_BLEND_SRC_OVER,
	RASTER_BLEND_SRC,
	RASTER_BLEND_ADD,
	RASTER_BLEND_MULTIPLY,
	RASTER_BLEND_SCREEN,
	RASTER_BLEND_DST_OUT,
	RASTER_BLEND_COUNT
};

/* Everything a draw call needs besides geometry. */
struct raster_style {
	uint32_t color;			/* 0xAARRGGBB, not premultiplied */
	enum raster_aa aa;
	enum raster_fill_rule rule;
	double line_width;		/* <= 0 or < 1 with aa none: hairline */
	enum raster_cap cap;
	enum raster_join join;
	double miter_limit;		/* ratio miter length / width, >= 1 */
	uint32_t seed;			/* for RASTER_AA_JITTER and _STOCHASTIC */
	enum raster_fill_method method;	/* for raster_fill_polygon */
	enum raster_blend blend;	/* every draw call's operator */
};

/* Default style: opaque white, exact AA, nonzero, scanline, hairline, butt, miter 4, SRC_OVER. */
struct raster_style raster_style_default(void);

/* 0 when every enum of style is in range and its numbers are finite, else -EINVAL. */
int raster_style_check(const struct raster_style *style);

/* Half the width a stroke of style covers: line_width / 2, or 1/2 for a hairline. */
double raster_style_half_width(const struct raster_style *style);

/*
 * How far past its points a stroke of style may set pixels: the half width
 * times what a miter or a square cap adds, plus one pixel of antialiasing.
 */
double raster_style_reach(const struct raster_style *style);

struct raster_ctx;

/* Create scratch state; NULL on allocation failure. destroy(NULL) is safe. */
struct raster_ctx *raster_ctx_create(void);
void raster_ctx_destroy(struct raster_ctx *ctx);

/*
 * Room for n points in ctx for the caller to fill and pass to a drawing
 * call (no drawing call uses it as scratch); valid until the next call of
 * this function. NULL on allocation failure.
 */
struct raster_point *raster_ctx_points(struct raster_ctx *ctx, size_t n);

/*
 * The same room as bytes of any data of the caller's (a mesh's vertices
 * and indices, say), aligned for any type: raster_ctx_points's buffer,
 * valid until the next call of either. NULL on allocation failure.
 */
void *raster_ctx_room(struct raster_ctx *ctx, size_t bytes);

/* Bytes of scratch memory ctx holds now. */
size_t raster_ctx_bytes(const struct raster_ctx *ctx);

/*
 * Let ctx's scratch grow to at most bytes in all (no limit when created).
 * A drawing call whose scratch would pass it fails with -E2BIG where it
 * would otherwise fail with -ENOMEM, and so does raster_ctx_points.
 */
void raster_ctx_set_limit(struct raster_ctx *ctx, size_t bytes);

/* Free every scratch buffer larger than keep bytes (it grows again when needed). */
void raster_ctx_trim(struct raster_ctx *ctx, size_t keep);

/* Check a surface description: 0 or -EINVAL. */
int raster_surface_check(const struct raster_surface *s);

/* The pixels a draw into s may touch: its clip within the surface. */
static inline struct raster_rect raster_surface_box(const struct raster_surface *s)
{
	return raster_rect_intersect(s->clip, raster_rect_of_size(s->width, s->height));
}

/* SRC: set every pixel of clip ∩ rect (all of clip when rect is NULL) to argb. */
int raster_clear(struct raster_surface *s, const struct raster_rect *rect, uint32_t argb);

/*
 * Fill a polygon made of ncontours closed contours; contour i has counts[i]
 * points, stored one after another in pts. Contours with fewer than 3 points
 * draw nothing. Coverage uses style->aa and style->rule, then style->blend.
 */
int raster_fill_polygon(struct raster_ctx *ctx, struct raster_surface *s,
			const struct raster_point *pts, const uint32_t *counts,
			uint32_t ncontours, const struct raster_style *style);

/*
 * n polygons of one contour each, polygon i of counts[i] points, one after
 * another in pts: each as raster_fill_polygon fills it, in order. The
 * first error is returned, *drawn the polygons filled before it (all n
 * when 0); drawn may be NULL when the count is not wanted.
 */
int raster_fill_polygons(struct raster_ctx *ctx, struct raster_surface *s,
			 const struct raster_point *pts, const uint32_t *counts, uint32_t n,
			 const struct raster_style *style, uint32_t *drawn);

/*
 * raster_fill_polygon of integer points: exactly the pixels of the same
 * values as doubles, every value valid. One contour of 3 to 8 points in
 * the clip, without a target (x11perf's triangles), takes no conversion
 * to doubles; any other polygon is widened into ctx's scratch first
 * (-ENOMEM, -E2BIG, nothing drawn; -EINVAL when ctx is NULL then).
 */
int raster_fill_polygon16(struct raster_ctx *ctx, struct raster_surface *s,
			  const struct raster_point16 *pts, const uint32_t *counts,
			  uint32_t ncontours, const struct raster_style *style);

/* raster_fill_polygons of integer points, each polygon as raster_fill_polygon16 fills it. */
int raster_fill_polygons16(struct raster_ctx *ctx, struct raster_surface *s,
			   const struct raster_point16 *pts, const uint32_t *counts, uint32_t n,
			   const struct raster_style *style, uint32_t *drawn);

/* Fill the axis-aligned rectangle [x, x+w) x [y, y+h); w, h may be negative. */
int raster_fill_rect(struct raster_ctx *ctx, struct raster_surface *s,
		     double x, double y, double w, double h,
		     const struct raster_style *style);

/*
 * The aliased hairline, defined geometrically so that A->B and B->A set the
 * same pixels and clipping changes nothing:
 *  1. Each endpoint is snapped to the 1/256-px grid: X = floor(256 x + 1/2),
 *     Y = floor(256 y + 1/2), as exact integers (they may exceed 64 bits).
 *  2. If X0 == X1 and Y0 == Y1 nothing is drawn.
 *  3. If |X1 - X0| >= |Y1 - Y0| the line is x-major: for every integer column
 *     i whose centre C = 256 i + 128 satisfies min(X0,X1) <= C <= max(X0,X1),
 *     it sets pixel (i, floor(Yc / 256)) where Yc = Y0 + (C - X0)(Y1 - Y0)/(X1 - X0)
 *     exactly (a value on a row boundary belongs to the row below it).
 *  4. Otherwise it is y-major, the same with x and y swapped.
 * Both endpoints are included, so a closed polyline hits shared vertices twice.
 *
 * Draw a line segment. With line_width <= 1 and aa none, an aliased
 * Bresenham hairline; with line_width <= 1 and any other aa, an antialiased
 * 1-px hairline; wider lines are stroked outlines filled by the polygon path.
 */
int raster_draw_line(struct raster_ctx *ctx, struct raster_surface *s,
		     struct raster_point a, struct raster_point b,
		     const struct raster_style *style);

/*
 * count lines, ends[2i] to ends[2i + 1], each exactly as raster_draw_line
 * draws it, in order; the surface, the style and every point are checked
 * first (nothing is drawn when one is bad). Cheaper per line than one call
 * each. On -ENOMEM the lines before the failing one are drawn.
 */
int raster_draw_lines(struct raster_ctx *ctx, struct raster_surface *s,
		      const struct raster_point *ends, size_t count,
		      const struct raster_style *style);

/*
 * raster_draw_lines of integer ends: exactly the pixels of the same values
 * as doubles, every value valid. An aliased hairline without a target
 * (x11perf's segments) takes no conversion and no check of a point; any
 * other style widens the points into ctx's scratch first (-ENOMEM, -E2BIG,
 * nothing drawn; -EINVAL when ctx is NULL then).
 */
int raster_draw_lines16(struct raster_ctx *ctx, struct raster_surface *s,
			const struct raster_point16 *ends, size_t count,
			const struct raster_style *style);

/*
 * Stroke a polyline of count points; closed joins the last point to the first.
 * Widths as in raster_draw_line: <= 1 with aa none, aliased hairlines per
 * segment; <= 1 otherwise, a 1 px wide stroke. The stroke is the union of
 * each segment's w-wide rectangle, at every inner vertex the join on the
 * outer side (miter while miter length / w <= miter_limit, else bevel; round:
 * the circular sector between the two outer corners), and at the two ends
 * of an open polyline the caps (round: a half disc; square: the rectangle
 * lengthened by w/2). Repeated consecutive points count once; a polyline
 * whose points are all equal draws a dot (disc or axis-aligned square of
 * side w) with round or square caps, nothing with butt caps.
 */
int raster_stroke_polyline(struct raster_ctx *ctx, struct raster_surface *s,
			   const struct raster_point *pts, uint32_t count,
			   bool closed, const struct raster_style *style);

/*
 * About how many outline points raster_stroke_polyline makes for one
 * round join turning by turn radians (0 … pi), or a round cap (pi), of a
 * stroke in style on s: round arcs are flattened to within 1/512 px where
 * they can be seen and clamped onto the surface's border elsewhere, so a
 * stroke millions of pixels wide costs about what its visible part does.
 * For a cost model; s need only have its size set.
 */
double raster_stroke_arc_points(const struct raster_style *style, const struct raster_surface *s,
				double turn);

/* ---- Triangle meshes, shading and depth ---- */

/* The attributes a mesh's vertices carry beyond x and y. */
#define RASTER_VERTEX_COLOR (1u << 0) /* per-vertex colour; without it style->color */
#define RASTER_VERTEX_Z (1u << 1)     /* depth; without it 0 */
#define RASTER_VERTEX_W (1u << 2)     /* perspective w > 0; without it 1 */
#define RASTER_VERTEX_UV (1u << 3)    /* texture coordinates, carried for textures */
#define RASTER_VERTEX_ALL 0xfu

/*
 * A vertex: its position in pixels, and the attributes the mesh's attrs
 * name (the others are ignored). Colour is 0xAARRGGBB, not premultiplied;
 * its four channels are interpolated straight, then premultiplied per pixel.
 * With RASTER_VERTEX_W every attribute, z included, is interpolated
 * perspective-correctly (a/w and 1/w are linear in screen space); without
 * it linearly in screen space.
 */
struct raster_vertex {
	double x, y;
	double z, w;
	double u, v;
	uint32_t color;
};

enum raster_topology {
	RASTER_TRIANGLES,	/* indices 3i, 3i+1, 3i+2 */
	RASTER_TRIANGLE_STRIP,	/* i, i+1, i+2 */
	RASTER_TRIANGLE_FAN,	/* 0, i+1, i+2 */
	RASTER_TOPOLOGY_COUNT
};

/* ---- Textures ---- */

/*
 * A texture: premultiplied ARGB32 texels (every channel <= its alpha),
 * owned by the caller, 1 .. RASTER_MAX_DIM a side. Texture coordinates
 * are normalized: (0, 0) is the texture's top-left corner, (1, 1) its
 * bottom-right one, so texel (i, j) covers [i/w, (i+1)/w) x [j/h, (j+1)/h)
 * and its centre is ((i + 1/2)/w, (j + 1/2)/h).
 *
 * mipmaps, for RASTER_FILTER_TRILINEAR: raster_mipmap_bytes() of memory
 * that raster_mipmap_build() filled from these texels, or NULL (trilinear
 * then samples as bilinear). Level k (1, 2, ...) is max(1, w >> k) by
 * max(1, h >> k), each texel the box-filtered mean of the texels of level
 * k - 1 it covers, down to 1 x 1.
 *
 * opaque: the caller vouches that every alpha is 255 (draws may then copy
 * in place of blending).
 */
struct raster_texture {
	const uint32_t *pixels;
	int32_t width, height;
	int32_t stride;		/* in texels, >= width */
	const uint32_t *mipmaps;
	bool opaque;
};

enum raster_filter {
	RASTER_FILTER_NEAREST,	 /* the texel whose square holds the sample point */
	RASTER_FILTER_BILINEAR,	 /* the four nearest texel centres, weighted */
	RASTER_FILTER_TRILINEAR, /* bilinear in the two mip levels of the pixel's footprint, blended */
	RASTER_FILTER_COUNT
};
/*
 * Every channel of a bilinear sample is within 1/2 + 3/256 (in 1/255) of
 * the filter's rule in exact arithmetic, the 1/2 being the rounding to 8
 * bits; a trilinear one within 2^-13 more (its blend of two levels in
 * single precision). Samples are premultiplied, and texels all equal give
 * that texel exactly.
 *
 * Trilinear's level of detail at a pixel is log2 of rho, the longer of
 * the two vectors (du/dx, dv/dx) and (du/dy, dv/dy) in texels per pixel
 * (exact derivatives of the interpolated coordinates at the pixel
 * centre): rho <= 1 samples level 0 bilinearly (magnification), a
 * fractional level l between levels floor(l) and floor(l) + 1 blends their
 * bilinear samples by the fraction, and a level past the last samples the
 * last.
 */

/* What a coordinate outside 0 .. 1 samples. */
enum raster_wrap {
	RASTER_WRAP_CLAMP,	/* the nearest edge texel */
	RASTER_WRAP_REPEAT,	/* the texture tiled */
	RASTER_WRAP_MIRROR,	/* tiled, every other copy mirrored */
	RASTER_WRAP_COUNT
};

/* A texture and how it is sampled. */
struct raster_sampler {
	const struct raster_texture *texture;
	enum raster_filter filter;
	enum raster_wrap wrap_u, wrap_v;
};

/* 0 when the texture's description is valid (pixels set, sizes in range), else -EINVAL. */
int raster_texture_check(const struct raster_texture *t);

/* Bytes of the mip levels 1 .. of a w x h texture (0 for 1 x 1). */
size_t raster_mipmap_bytes(int32_t width, int32_t height);

/*
 * Fill mem (raster_mipmap_bytes() of t's size) with t's mip levels, where
 * they depend on the texels in dirty (all of them when dirty is NULL): a
 * texture updated in part rebuilds the levels over that part alone.
 * 0 or -EINVAL.
 */
int raster_mipmap_build(const struct raster_texture *t, uint32_t *mem,
			const struct raster_rect *dirty);

struct raster_mesh {
	const struct raster_vertex *vertices;
	uint32_t nvertices;
	uint32_t attrs;			/* RASTER_VERTEX_* bits */
	const uint32_t *indices;	/* NULL: 0, 1, ..., nindices - 1 */
	uint32_t nindices;		/* a list's is a multiple of 3 */
	enum raster_topology topology;
	/*
	 * NULL: untextured. Otherwise attrs must have RASTER_VERTEX_UV and
	 * each pixel's colour is the texture sampled at the pixel centre's
	 * (u, v) (perspective-correct with RASTER_VERTEX_W), times the
	 * pixel's colour as an untextured mesh has it (per channel, /255):
	 * white leaves the texels as they are. A pixel whose colour is taken
	 * at the point of a triangle nearest its centre (see below) samples
	 * the texture at that point's (u, v).
	 */
	const struct raster_sampler *sampler;
};

enum raster_depth_func {
	RASTER_DEPTH_NEVER,
	RASTER_DEPTH_LESS,
	RASTER_DEPTH_LEQUAL,
	RASTER_DEPTH_EQUAL,
	RASTER_DEPTH_GREATER,
	RASTER_DEPTH_GEQUAL,
	RASTER_DEPTH_NOTEQUAL,
	RASTER_DEPTH_ALWAYS,
	RASTER_DEPTH_FUNC_COUNT
};

/*
 * A depth buffer: one float per pixel of the surface it is drawn with (the
 * same width and height), the value a fragment's z is compared with. A
 * fragment's z is the vertices' z interpolated (perspective-correctly with
 * W), rounded to float and stored as it is: with z an eye-space depth,
 * depths are resolved to float's precision (some 2^-24 of the depth) near
 * and far alike, whatever the ratio of far to near (there is no z/w).
 */
struct raster_depth {
	float *z;
	int32_t width, height;
	int32_t stride;		/* in floats, >= width */
};

/* How a draw uses a depth buffer: the fragment passes when z func stored. */
struct raster_depth_test {
	enum raster_depth_func func;
	bool write;		/* a passing fragment stores its z */
};

/*
 * Set every value of depth inside rect (all of it when rect is NULL) to z:
 * 0, or -EINVAL for a bad buffer or a z that is not finite.
 */
int raster_depth_clear(struct raster_depth *depth, const struct raster_rect *rect, float z);

/*
 * Draw a triangle mesh with style's colour (when the vertices carry none),
 * aa mode, seed and blend, textured when mesh->sampler is set. A mesh is one shape: every pixel is
 * blended once, with the mesh's coverage there, so triangles that share
 * an edge or a vertex leave no seam and blend nothing twice; a pixel
 * centre inside the union of the triangles (the top-left rule on shared
 * edges) is drawn exactly once in aa none. Each pixel's colour is the
 * interpolated colour, at its centre, of the triangle that owns it: the
 * last one in the mesh's order to contain the centre and pass the depth
 * test (with depth writes, the nearest); at pixels whose centre no
 * triangle contains, a triangle touching the pixel, evaluated at its
 * point nearest the centre (the nearest such triangle). In
 * RASTER_AA_ADAPTIVE with per-vertex colour, colour is sampled too: a pixel
 * where the triangles touching it differ in colour by more than a few
 * 1/255 gets the mean over its covered part, each triangle weighted by its
 * area there. Degenerate triangles (no area once snapped to 1/256 px)
 * draw nothing.
 *
 * depth NULL: no depth test. Otherwise the test is made once per pixel, at
 * its centre, in every aa mode: pixels whose centre lies inside write
 * their z when test->write; the antialiased pixels of the silhouette, whose
 * centre lies outside every triangle, are tested and never write.
 * Surfaces that meet inside a mesh or a depth buffer are resolved at pixel
 * centres (aliased); the mesh's outline is antialiased.
 *
 * Every vertex, index and enum is checked first: -EINVAL (nothing drawn)
 * for an index out of range, NaN or Inf in an attribute the mesh carries,
 * w <= 0, a list's count not a multiple of 3, an unknown attribute bit, a
 * depth buffer whose size is not the surface's or that comes without a
 * test. All scratch is reserved before anything is drawn, so -ENOMEM and
 * -E2BIG leave the surface and the depth buffer as they were too.
 */
int raster_draw_mesh(struct raster_ctx *ctx, struct raster_surface *s,
		     const struct raster_mesh *mesh, const struct raster_style *style,
		     struct raster_depth *depth, const struct raster_depth_test *test);

/*
 * Draw the texture into the quad q[0] q[1] q[2] q[3], which the texture's
 * corners (0, 0), (1, 0), (1, 1), (0, 1) map to, with sampler's filter
 * (its wrap applies only to samples a filter takes past the texture's
 * edge), style's aa mode, seed and blend. The mapping is the projective
 * one of the unit square onto the quad (affine for a parallelogram, the
 * identity's scale and shift for an axis-aligned rectangle), exact for a
 * quad in perspective; a quad that is not convex, or whose corners are
 * not in order around it, is -EINVAL; one with no area at all (its corners
 * on one line, as a rectangle of width or height 0) draws nothing. The
 * texels are not modulated by style->color. A quad that maps texels 1:1 onto whole pixels draws them
 * as they are (copied where the texture is opaque and the blend SRC_OVER
 * or SRC). 0, -EINVAL (nothing drawn), -ENOMEM or -E2BIG.
 */
int raster_draw_image(struct raster_ctx *ctx, struct raster_surface *s,
		      const struct raster_sampler *sampler, const struct raster_point q[4],
		      const struct raster_style *style);

/* ---- Stencil, masks and colour writes ---- */

/*
 * A stencil buffer: one 8-bit value per pixel of the surface it is drawn
 * with (the same width and height).
 */
struct raster_stencil {
	uint8_t *v;
	int32_t width, height;
	int32_t stride;		/* in bytes, >= width */
};

/* Comparisons of the stencil test, in enum raster_depth_func's order. */
enum raster_stencil_func {
	RASTER_STENCIL_NEVER,
	RASTER_STENCIL_LESS,
	RASTER_STENCIL_LEQUAL,
	RASTER_STENCIL_EQUAL,
	RASTER_STENCIL_GREATER,
	RASTER_STENCIL_GEQUAL,
	RASTER_STENCIL_NOTEQUAL,
	RASTER_STENCIL_ALWAYS,
	RASTER_STENCIL_FUNC_COUNT
};

/* What a fragment does to the stencil value v it was tested against. */
enum raster_stencil_op {
	RASTER_STENCIL_KEEP,		/* v */
	RASTER_STENCIL_ZERO,		/* 0 */
	RASTER_STENCIL_REPLACE,		/* ref */
	RASTER_STENCIL_INCR,		/* min(v + 1, 255) */
	RASTER_STENCIL_DECR,		/* max(v - 1, 0) */
	RASTER_STENCIL_INCR_WRAP,	/* (v + 1) mod 256 */
	RASTER_STENCIL_DECR_WRAP,	/* (v - 1) mod 256 */
	RASTER_STENCIL_INVERT,		/* ~v */
	RASTER_STENCIL_OP_COUNT
};

/*
 * How a draw tests and writes a stencil buffer, as OpenGL's stencil test
 * without a depth-fail case: a fragment passes when
 * (ref & mask) func (v & mask), e.g. LESS: (ref & mask) < (v & mask).
 * It then applies op_pass, else op_fail, and stores
 * (v & ~write_mask) | (op(v) & write_mask). The fragments of a draw are
 * the pixels its coverage is not 0 at and the clip mask (when there is
 * one) is not 0 at, each once: the pixel centres it contains in
 * RASTER_AA_NONE (the stencil is aliased there, as OpenGL's is), every
 * pixel it touches in the antialiased modes (smooth clip edges come from a
 * mask, below). A draw's colour does not matter: a transparent one tests
 * and writes the stencil and the masks as any other. A mesh's fragments
 * are those that pass its depth test; its depth writes do not wait for
 * the stencil test (a pixel that fails it still stores its z).
 */
struct raster_stencil_test {
	enum raster_stencil_func func;
	uint8_t ref, mask;
	enum raster_stencil_op op_fail, op_pass;
	uint8_t write_mask;
};

/*
 * An antialiased clip mask: one coverage value 0 .. 255 per pixel of the
 * surface it is drawn with. Where a draw is multiplied by a mask, its
 * coverage c at a pixel becomes c * m / 255, rounded to whole 1/255, then
 * blended (which rounds once more): the product of the two coverages, as
 * a mask means. A mask written with shape A's exact coverage and a shape
 * B drawn through it give pixels within 1.7/255 of the colour times
 * cov_A cov_B (measured, tests/unit/test_stencil.c). The product is not
 * the area of A ∩ B where both edges cross a pixel: there it is off by
 * 7.9/255 on average and up to 53/255 (two edges crossing one pixel at
 * an angle), as every coverage-mask clip is; where one of them covers the
 * pixel wholly it is exact.
 */
struct raster_mask {
	uint8_t *a;
	int32_t width, height;
	int32_t stride;		/* in bytes, >= width */
};

/*
 * How a draw writes its coverage c (after the clip mask and the stencil
 * test: 0 where that fails) into a mask m, in 1/255 units, each product
 * rounded once to nearest. REPLACE and INTERSECT change m over all of
 * the surface's clip ∩ surface (c is 0 outside the draw), UNION and
 * SUBTRACT only where the draw touches.
 */
enum raster_mask_op {
	RASTER_MASK_REPLACE,	/* m = c */
	RASTER_MASK_INTERSECT,	/* m = m c */
	RASTER_MASK_UNION,	/* m = c + m (1 - c) */
	RASTER_MASK_SUBTRACT,	/* m = m (1 - c) */
	RASTER_MASK_OP_COUNT
};

/*
 * What every drawing call on a surface whose target is set tests and
 * writes besides its pixels (raster_clear ignores it, as glClear ignores
 * the stencil test). Each buffer named must have the surface's width and
 * height. At each pixel the draw touches, in this order: its coverage is
 * multiplied by clip_mask; the stencil test is made (a failing pixel
 * counts as coverage 0 below); stencil is written; mask_out is written
 * with mask_op; unless no_color, the pixel is blended with the style's
 * operator at that coverage. clip_mask and mask_out may be the same
 * buffer (each pixel reads its value before writing it).
 *
 * A draw through a target is made in two steps, so it costs more than a
 * plain one (measured at 1920x1080: 3.1 to 3.7 times antialiased, 3.7
 * to 6.3 times aliased, 8 times for aliased lines, whose box is mostly
 * empty; bench/, "target"): its coverage (and, for meshes with
 * colours or a texture and images, its colours) goes to scratch surfaces
 * the size of the surface in ctx, one or two of 4 bytes a pixel (and the
 * depth under the draw, for a mesh with colours and depth writes), over
 * the draw's bounding box, then is applied there. It needs a ctx
 * (-EINVAL without one). Every input is checked first and nothing is
 * written, stencil, masks and depth included, when a check fails or
 * scratch cannot grow.
 *
 * A draw through a target is one shape: each pixel is blended once, with
 * the draw's coverage there, so the pixels where an aliased polyline's
 * segments meet, or where lines of one raster_draw_lines call overlap,
 * are blended once (with the union of the coverages), not once per line.
 * A target whose test always passes and keeps, without masks, otherwise
 * gives the plain draw's pixels bit for bit, except for draws whose
 * colour varies per pixel (meshes with colours or a texture, images)
 * under SRC, MULTIPLY, SCREEN and DST_OUT, whose colours at partial
 * coverage are rounded to whole 1/255 once more: within 1/255 of the plain
 * draw (MULTIPLY 2/255).
 */
struct raster_target {
	struct raster_stencil *stencil;			/* NULL: no stencil test */
	const struct raster_stencil_test *stencil_test;	/* with stencil */
	const struct raster_mask *clip_mask;		/* NULL: none */
	struct raster_mask *mask_out;			/* NULL: none */
	enum raster_mask_op mask_op;
	bool no_color;		/* leave the pixels as they are */
};

/*
 * 0 when t's buffers and enums are valid for a surface of w x h (a
 * stencil with its stencil_test), else -EINVAL.
 */
int raster_target_check(const struct raster_target *t, int32_t width, int32_t height);

/*
 * Set every value of stencil inside rect ∩ the buffer (all of it when
 * rect is NULL) to v: 0 or -EINVAL.
 */
int raster_stencil_clear(struct raster_stencil *stencil, const struct raster_rect *rect, uint8_t v);

/* Set every value of mask inside rect ∩ the buffer (all of it when NULL) to a: 0 or -EINVAL. */
int raster_mask_clear(struct raster_mask *mask, const struct raster_rect *rect, uint8_t a);

/* ---- Accumulation ---- */

/*
 * An accumulation buffer: four floats per pixel (premultiplied r, g, b, a
 * of 0 .. 1, in that order) of the surface it is used with. Float, not 16
 * bits: weights of either sign and any size (glAccum's MULT and ADD, a
 * running difference) neither clip nor lose their low bits; 24-bit
 * mantissas keep 64 sums of 8-bit values exact to 2^-16.
 */
struct raster_accum {
	float *rgba;
	int32_t width, height;
	int32_t stride;		/* in floats, >= 4 * width */
};

enum raster_accum_op {
	RASTER_ACCUM_LOAD,	/* acc = value * surface */
	RASTER_ACCUM_ACCUM,	/* acc += value * surface */
	RASTER_ACCUM_MULT,	/* acc *= value */
	RASTER_ACCUM_ADD,	/* acc += value */
	RASTER_ACCUM_RETURN,	/* surface = value * acc, clamped to 0 .. 1, each channel <= alpha, rounded once */
	RASTER_ACCUM_OP_COUNT
};

/*
 * glAccum over the pixels of s inside rect (clip ∩ surface when rect is
 * NULL; else rect ∩ clip ∩ surface), premultiplied channels read as
 * v / 255. RETURN rounds each channel to nearest once and writes the
 * pixels alone (s's target is ignored, as raster_clear ignores it). 0, or
 * -EINVAL for a bad surface, a bad buffer (not s's size, stride under
 * 4 * width), op or a value that is not finite (nothing written then).
 */
int raster_accum(struct raster_accum *acc, struct raster_surface *s, enum raster_accum_op op,
		 float value, const struct raster_rect *rect);

/* ---- Motion blur ---- */

/*
 * Where a moving shape is at one instant: p maps to
 * pivot + scale * R(angle) (p - pivot) + (tx, ty), R the rotation by angle
 * radians (clockwise on a y-down screen for angle > 0).
 */
struct raster_pose {
	double tx, ty;
	double angle;
	double scale;		/* > 0 */
};

/* Where the time samples of a motion lie in the shutter interval [0, 1). */
enum raster_time {
	RASTER_TIME_REGULAR,	/* (i + 1/2) / n */
	RASTER_TIME_JITTER,	/* (i + u_i) / n, u_i uniform in [0, 1) */
	RASTER_TIME_STOCHASTIC,	/* u_i: n times uniform in [0, 1) */
	RASTER_TIME_COUNT
};

/*
 * A shape moving over the shutter: at time t in [0, 1) its pose is the
 * poses' tx, ty, angle and scale interpolated linearly from from (t = 0)
 * to to (t = 1); samples time samples (1 .. RASTER_MAX_TIME_SAMPLES)
 * placed by time, jitter and stochastic ones drawn from seed (the same
 * seed, the same instants). Both poses' numbers and the pivot must be
 * finite, both scales > 0.
 */
#define RASTER_MAX_TIME_SAMPLES 256
struct raster_motion {
	struct raster_point pivot;
	struct raster_pose from, to;
	uint32_t samples;
	enum raster_time time;
	uint32_t seed;
};

/*
 * Fill the polygon (as raster_fill_polygon takes it) moving by motion:
 * its coverage at each time sample, in style's aa mode, rule and seed
 * (every instant the same spatial samples), is summed and the mean,
 * rounded once, blended once per pixel with style's colour and operator
 * (and s's target, as one draw), so the pixel is the time average of the
 * coverage (motion blur; temporal antialiasing). One sample of a pose
 * that does not move is raster_fill_polygon's picture. The work is the
 * instants' fills over their own bounding boxes and one pass over the
 * union of those boxes (within clip ∩ surface), the sweep, not the
 * surface. 0, -EINVAL (nothing drawn; also when a pose carries a point
 * past double's range at some instant), -ENOMEM or -E2BIG (nothing drawn
 * either).
 */
int raster_fill_polygon_motion(struct raster_ctx *ctx, struct raster_surface *s,
			       const struct raster_point *pts, const uint32_t *counts,
			       uint32_t ncontours, const struct raster_motion *motion,
			       const struct raster_style *style);

/*
 * When time sample i (< motion->samples) of the shutter [0, 1) is taken, as
 * raster_fill_polygon_motion takes it (the daemon's cost model poses its
 * instants there).
 */
double raster_motion_time(const struct raster_motion *motion, uint32_t i);

/*
 * Instant t of the shutter as raster_fill_polygon_motion moves the polygon
 * there: p -> p + m (p - pivot) + (tx, ty), m = scale R(angle) - I of the
 * pose interpolated between from and to without overflow (still: m = 0,
 * p moved by (tx, ty) alone); raster_motion_move moves a point by it, as
 * the fill does (the daemon's cost model poses its instants so).
 */
struct raster_instant {
	double m00, m01, m10, m11;
	double tx, ty;
	bool still;
};
struct raster_instant raster_motion_instant(const struct raster_motion *motion, double t);
struct raster_point raster_motion_move(const struct raster_instant *in, struct raster_point pivot,
				       struct raster_point p);

/* ---- Flood fill ---- */

enum raster_flood_mode {
	RASTER_FLOOD_SEED,	/* the connected pixels of the seed's colour */
	RASTER_FLOOD_BOUNDARY,	/* the connected pixels not of the boundary colour */
	RASTER_FLOOD_MODE_COUNT
};

/*
 * A flood fill from pixel (x, y) of the surface's drawing box (clip ∩
 * surface). A pixel p "matches" colour k when every channel of the two
 * premultiplied pixels differs by at most tolerance (0 .. 255). The
 * region is the pixels connected to the seed (4: by edges; 8: by edges
 * and corners) through pixels of the box that match the seed's colour
 * (SEED), or that do not match boundary (BOUNDARY, boundary
 * 0xAARRGGBB not premultiplied), all judged on the surface as it was
 * before the fill. A seed outside the box, or, in BOUNDARY mode, one that
 * matches boundary, fills nothing (0 returned) and writes nothing, the
 * target's stencil and masks included. Every pixel of the region is
 * blended once with style's colour and operator at full coverage; the
 * surface's target applies as to any draw (the region's pixels are its
 * fragments, at coverage 255 before the clip mask).
 */
struct raster_flood {
	int32_t x, y;
	enum raster_flood_mode mode;
	uint32_t connectivity;	/* 4 or 8 */
	uint32_t boundary;
	uint32_t tolerance;
};

/*
 * Fill the region flood names: span by span with an explicit stack or
 * queue in ctx, its memory proportional to the region's runs of pixels
 * (maximal horizontal runs, not its pixels: at most 64 bytes a run,
 * buffers doubling as they grow included, plus 8 KiB), its time linear
 * in the pixels it fills and scans. When every region pixel becomes one
 * colour that does not match the seed's (SEED mode, no target, style SRC,
 * or SRC_OVER or DST_OUT of an opaque colour) and the stack's bound for
 * the box (24 bytes a pixel pair, doubled) fits ctx's limit, the region
 * is painted as it is found; otherwise it is found whole before anything
 * is painted. *filled (when not NULL) gets the region's pixel count. 0,
 * -EINVAL (bad enum, connectivity or tolerance; nothing drawn), -E2BIG
 * (the stack would pass ctx's limit; nothing drawn) or -ENOMEM (scratch
 * could not grow; when painting as it is found, part of the region may be
 * painted).
 */
int raster_flood_fill(struct raster_ctx *ctx, struct raster_surface *s,
		      const struct raster_flood *flood, const struct raster_style *style,
		      uint64_t *filled);

/* ---- Paths: lines and Bézier curves ---- */

/*
 * An affine map: a point (x, y) goes to (xx x + xy y + x0, yx x + yy y + y0).
 * Every number must be finite; a map whose linear part is singular
 * (xx yy - xy yx == 0) flattens the path to no area and draws nothing.
 */
struct raster_affine {
	double xx, xy, yx, yy;
	double x0, y0;
};

/* The identity map. */
struct raster_affine raster_affine_identity(void);

/*
 * What each op of a path takes from its points, in order: MOVE one (the
 * start of a new contour, which closes the one before it), LINE one (the
 * end), QUAD two (the control point, the end), CUBIC three (two control
 * points, the end). Every contour is closed by a straight edge back to its
 * MOVE; a path that does not begin with MOVE is -EINVAL. These are
 * FreeType's and TrueType's outlines (conic = quadratic) and PostScript's.
 */
enum raster_path_op {
	RASTER_PATH_MOVE,
	RASTER_PATH_LINE,
	RASTER_PATH_QUAD,
	RASTER_PATH_CUBIC,
	RASTER_PATH_OP_COUNT
};

struct raster_path {
	const uint8_t *ops;		/* enum raster_path_op */
	uint32_t nops;
	const struct raster_point *pts;	/* as many as the ops take, no more */
	uint32_t npts;
};

/*
 * The most a flattened curve may stray from the curve: 1/1024 px, after
 * the map (so in pixels of the surface). The coverage of a pixel changes
 * by at most the distance an edge moves times the length of the edge
 * inside the pixel (at most sqrt 2), 0.35/255 here; the exact fill's
 * 1/1024-px cells add at most 0.25/255 (vertices snapped to them) and
 * 0.13/255 (crossings of row boundaries rounded to them), its rounding
 * to 8 bits 1/2, so a path's pixels lie within 1.23/255 of its exact
 * area coverage (measured on curves and blobs of 4 to 2000 px under
 * rotations: at most 0.87/255, tests/unit/test_path.c).
 */
#define RASTER_PATH_TOLERANCE (1.0 / 1024)

/*
 * Flatten path, mapped by m (NULL: the identity), into closed polylines:
 * every curve cut into the fewest equal parameter steps that keep it
 * within tolerance (> 0; RASTER_PATH_TOLERANCE for raster_fill_path) of
 * the polyline, a bound proved from its control points (a chord h long
 * in t strays by at most h^2 / 8 times the largest |B''|: for a
 * quadratic |p0 - 2 p1 + p2| / 4 over n^2; for a cubic 3/4 of the larger
 * of its two second differences over n^2). *pts, *counts and
 * *ncontours describe the contours as raster_fill_polygon takes them,
 * held in ctx's room (raster_ctx_points) until its next use. A curve
 * whose parts would pass RASTER_PATH_MAX_POINTS in all is -E2BIG. 0,
 * -EINVAL (an op out of range, too few or too many points, a point or m
 * not finite, tolerance not > 0), -ENOMEM or -E2BIG.
 */
#define RASTER_PATH_MAX_POINTS (1u << 22)
int raster_path_flatten(struct raster_ctx *ctx, const struct raster_path *path,
			const struct raster_affine *m, double tolerance,
			const struct raster_point **pts, const uint32_t **counts,
			uint32_t *ncontours);

/*
 * Fill path mapped by m (NULL: the identity) as raster_fill_polygon fills
 * its flattening within RASTER_PATH_TOLERANCE: style's aa mode, rule,
 * colour, blend and s's target. The flattening lives in ctx's own scratch,
 * not in its room: points the caller holds there stay valid. 0, -EINVAL
 * (nothing drawn), -ENOMEM or -E2BIG (nothing drawn either).
 */
int raster_fill_path(struct raster_ctx *ctx, struct raster_surface *s,
		     const struct raster_path *path, const struct raster_affine *m,
		     const struct raster_style *style);

/*
 * The exact area coverage of path mapped by m under rule, as
 * raster_fill_path with RASTER_AA_EXACT computes it, written into mask:
 * mask->a[y * stride + x] becomes the coverage (0 .. 255, rounded to
 * nearest) of the pixel [x, x + 1) x [y, y + 1) of the path's coordinates
 * after m, for every pixel of the mask; what the path does not cover is 0.
 * A glyph's coverage is made here once and drawn many times with
 * raster_draw_coverage. 0, -EINVAL (a bad mask, rule, path or m; the mask
 * unchanged), -ENOMEM or -E2BIG (unchanged too).
 */
int raster_path_coverage(struct raster_ctx *ctx, struct raster_mask *mask,
			 const struct raster_path *path, const struct raster_affine *m,
			 enum raster_fill_rule rule);

/*
 * The exact area coverage of the polygon pts, counts, ncontours (as
 * raster_fill_polygon takes it) under rule into mask, as
 * raster_path_coverage writes it: the same bytes as raster_path_coverage
 * of a path of those points as lines with the identity map. 0, -EINVAL (a
 * bad mask or rule, a point not finite; the mask unchanged), -ENOMEM or
 * -E2BIG (unchanged too).
 */
int raster_polygon_coverage(struct raster_ctx *ctx, struct raster_mask *mask,
			    const struct raster_point *pts, const uint32_t *counts,
			    uint32_t ncontours, enum raster_fill_rule rule);

/*
 * Draw style's colour at the coverage cov gives, with cov's pixel (0, 0)
 * on the surface's pixel (x, y) (any integers: the part of cov that falls
 * outside clip ∩ surface is not drawn), blended with style->blend, through
 * s's target as any draw. style's aa mode and rule do not matter. A pixel
 * drawn at coverage c is the pixel raster_fill_polygon gives a shape of
 * exact coverage c there, bit for bit, without a target and with one. The
 * work is cov's pixels within the drawing box: zero bytes of coverage are
 * skipped a word at a time. 0, -EINVAL (nothing drawn), -ENOMEM or
 * -E2BIG (a target's scratch; nothing drawn).
 */
int raster_draw_coverage(struct raster_ctx *ctx, struct raster_surface *s,
			 const struct raster_mask *cov, int32_t x, int32_t y,
			 const struct raster_style *style);

/* A coverage mask whose pixel (0, 0) lands on the surface's pixel (x, y). */
struct raster_placed_mask {
	struct raster_mask mask;
	int32_t x, y;
};

/*
 * raster_draw_coverage of masks[0], masks[1], ... masks[n - 1] in that
 * order, the same pixels, with what is checked checked once for them all
 * (a line of text's glyphs in one call). 0, -EINVAL (a bad mask among
 * them: nothing drawn), -ENOMEM or -E2BIG (a target's: the masks before
 * the one that failed drawn).
 */
int raster_draw_coverages(struct raster_ctx *ctx, struct raster_surface *s,
			  const struct raster_placed_mask *masks, uint32_t n,
			  const struct raster_style *style);

/* ---- Tessellation ---- */

struct raster_triangle {
	struct raster_point a, b, c;	/* (b - a) x (c - a) > 0: clockwise as seen on screen (y down) */
};

/*
 * Decompose the region that ncontours contours (as raster_fill_polygon
 * takes them) enclose under rule into triangles that do not overlap and
 * whose union is the region: concave contours, holes, self-intersections.
 * *tris points into ctx's scratch, valid until the next call with ctx;
 * *count may be 0. 0, -EINVAL (NaN/Inf), -ENOMEM or -E2BIG.
 */
int raster_tessellate(struct raster_ctx *ctx, const struct raster_point *pts,
		      const uint32_t *counts, uint32_t ncontours, enum raster_fill_rule rule,
		      const struct raster_triangle **tris, size_t *count);

/*
 * SRC_OVER of n premultiplied ARGB32 pixels src (every channel <= its
 * alpha) onto the n XRGB pixels dst (X byte 0), leaving it 0: dst becomes
 * src + dst * (255 - alpha) / 255 per channel, correctly rounded. For a
 * compositor's rows: opaque and transparent runs cost a copy and a skip.
 */
void raster_compose_row(uint32_t *restrict dst, const uint32_t *restrict src, size_t n);

#endif
