/* SPDX-License-Identifier: MIT */
/*
 * Long draws in bands of rows, and the refusal of draws that no split
 * bounds. The daemon is one thread, so a request that would keep it busy
 * for long (a huge random polygon, a wide stroke of thousands of long
 * crossing segments) is carried out over several loop turns, one band of
 * the clip's rows per turn, and the other clients are served between
 * bands. Band by band gives the pixels of all at once but where the
 * rasterizer's rounding of the points at which a clip cuts edges decides:
 * two 8-bit steps of coverage at most, and aliased pixels whose centre
 * lies within 1/256 px of an edge (tests/integration/test_daemon_bands.c).
 * The connection's later requests wait for the last band, and bands are
 * drawn every other loop turn.
 *
 * The cost model, in units of about a nanosecond of CPU on the machine the
 * constants were measured on (2 shared cores; the calibration is described
 * in tests/hostile/README.md, and `rasterbench cost` measures the image,
 * textured-mesh and texture work terms against the model). Each row of the clip gets a cost, summed in
 * a difference array over the clip's rows (O(points + rows)):
 *  - each edge of a fill adds, to each row it crosses, the cells the scan
 *    converter visits there: its columns inside the clip over its rows,
 *    plus one (exact AA); or one crossing per sub-row of the AA mode;
 *  - a stroke's segment adds its outline's edges (two sides grown by the
 *    half width, two ends), a round join or cap two edges over the rows of
 *    its disc, and the pixels the stroke covers in each row;
 *  - every fill call adds the pixels of its bounding box in each row
 *    (blending costs too: a translucent full-surface stroke repeated
 *    32,768 times is 1.2e10 blends), and its set-up over its rows (300;
 *    through a target, its capture's 8 per column of the clip, or where
 *    the mask is replaced or intersected, that mask zeroed over every row
 *    of the clip, BAND_MASK_ROW and BAND_MASK_PIXEL; and its set-up, 600,
 *    in each band's preparation, a call of no point too); a POLYGONS'
 *    polygon 16 more in each band's preparation, for its call; a plain
 *    aliased or exact polygon's, where they are fewer, only the pixels
 *    the triangles from its points' mean to its edges reach in each row
 *    (as through a target, below: its spans lie where it covers);
 *  - through a target, a fill call's box is scanned for fragments (0.1 a
 *    pixel) and each pixel it may cover costs BAND_TARGET_PIXEL: in each
 *    row the pixels the triangles from its points' mean to its edges
 *    reach there (their width, and where both sides lean the same way
 *    the slower one's slant: every pixel of non-zero winding lies in one
 *    of them), when these are fewer than its box's; where the stencil
 *    and the clip mask under a fill call's box are read (a fill's), such
 *    a pixel costs BAND_TARGET_ONE and each run of the apply step
 *    BAND_TARGET_RUN: in each row of the box one for each pixel whose
 *    values differ from its left neighbour's where the call may cover
 *    (between its leftmost and rightmost edges in the row or a block of
 *    rows, grown by a pixel; the apply step skips pixels of no coverage)
 *    and one more, and one for each edge in the row (antialiased, each
 *    of its partial pixels);
 *    after calls of the same POLYGONS that may write them, also two for
 *    each such call's box that meets its own and one for each of their
 *    edges' (as its own) whose pixels may lie in its columns;
 *  - an aliased hairline adds its pixels;
 *  - a mesh's triangle adds each of its rows walked (10), its set-up at
 *    its first row (600), the pixels of
 *    its bounding box (clipped) in each of its rows, for its owner and the
 *    depth test, and each pixel it covers shaded (1), antialiased its
 *    coverage resolved as an image's (the AA mode's cost less aliased's,
 *    below) and its share of its strip's outline; the mesh's box adds its
 *    pixels once (the mask cleared and blended); antialiased, the outline
 *    the mask is filled from adds its edges as a fill's: the triangles'
 *    edges less those that cancel (a -> b and b -> a between the same
 *    points, found by hashing, as raster/mesh_ring.c drops them), so that
 *    a grid of shared edges costs its rim;
 *  - a fill call of one ring inside the clip that the rasterizer fills
 *    by its convex paths (plain, aliased or exact; aliased any ring whose
 *    y turns twice, raster/fill_convex.c's span walk, exact a convex one)
 *    costs what those do: its set-up (50, exact 80) and points (15, 40,
 *    in the preparation) for 300 and 150, each edge in each row whose
 *    samples or cells it crosses 16 (exact 17 and its cells) for 14 or
 *    30, a level edge nothing, and in each row the wider of its top and
 *    bottom spans where all its points lie on its box's top or bottom (a
 *    trapezoid of level sides: its width is linear between them) for its
 *    box's width;
 *  - a fill drawn by its tessellation (SET_FILL_METHOD) counts each edge
 *    three times (trapezoid sides and their diagonals);
 *  - an exact fill (each polygon of POLYGONS, each instant of a MOTION,
 *    as a fill of its own; nothing for a convex polygon inside the clip)
 *    adds, in each row of e pieces, the pixels where edges that are not
 *    neighbours meet, each resolved over the row's pieces, COST_OVERLAP ·
 *    e · min(width, 3 (e - 2)), their strips' steps as if all of them
 *    met in its pixels (those ending in the row resolved as parts left of
 *    the pixels right of them), and for pieces across many columns, the
 *    pixels each pair of its edges may share (one contour of at most 256
 *    edges, a MOTION's in each instant too) or else each piece's columns
 *    at the most parts a pixel has (band.c);
 *  - an image (IMAGE) costs what the rasterizer's path for it does
 *    (measured with `rasterbench cost` on 800 x 480, the estimate 1.2-2.5
 *    times the time there): texels 1:1 on whole pixels, each pixel of its
 *    box (clipped) a row copied (0.2, opaque under SRC_OVER or SRC) or a
 *    texel blended (0.35, and the operator's in a run); an axis-aligned
 *    rectangle sampled nearest or bilinear (trilinear when magnified)
 *    aliased or on whole pixels, each pixel of its box from tables of taps
 *    (1.6 and 5.5, 3 more times the share of a cache line a tap steps over
 *    in a texture over 1 MiB, and the operator's in a run); any other
 *    quad, drawn as a textured mesh
 *    of two triangles, its four edges as a fill's and each pixel it covers
 *    in each row (its width between its corners is linear in y: each slab
 *    between two corners' heights is costed in four parts of rows at
 *    their wider ends, clipped) at the AA mode's cost (3 aliased or
 *    exact, 4.5, 6, 9.5, 14.5 for grid 2, 4, 8, 16, 6.5 jitter, 15.5
 *    stochastic, 11.5 adaptive: more samples of the mask resolved), plus the
 *    filter's sample (4 nearest, 5 bilinear, 40 trilinear, 5 when it is
 *    magnified and so bilinear), perspective where the quad is no
 *    parallelogram (3, 12, 28), far taps (and 4 nearest, 3.5 bilinear
 *    for any texture over 1 MiB minified, or stepped over a cache line a
 *    pixel along one axis) and the operator;
 *  - a blend operator other than SRC_OVER adds to each pixel a mesh or
 *    an image blends on its own 14 (SRC), 16 (ADD, DST_OUT), 21
 *    (MULTIPLY), 22 (SCREEN): an untextured mesh's pixels, those of a
 *    mesh refining adaptive colour samples, and (antialiased) a textured
 *    one's or an image's along its outline, whose coverage is partial;
 *    the others (full coverage, a run of texels) are blended four at a
 *    time, 0.6 (SRC, SCREEN, DST_OUT), 0.4 (ADD), 1.3 (MULTIPLY);
 *  - a textured mesh's triangle adds, to each pixel it covers (as an
 *    image's quad), its sample: 12 nearest, 12 bilinear, 36 trilinear
 *    with its u v within 0 .. 1, 14, 17, 60 past them (the wrap's path),
 *    perspective (W) 3, 12, 28 more;
 *  - an exact image's or mesh's outline adds 80 to each pixel it crosses
 *    (the mask's cells, the pixel's nearest triangle found where none
 *    holds its centre, its sample and blend alone);
 *  - far taps: a nearest or bilinear sample of a texture over 1 MiB
 *    minified so that a pixel steps over rho texels along both of its
 *    axes (rho the fewer: a quad's side over the texture's, a triangle's
 *    u v derivatives), each tap a cache line of its own, adds 3.5 or 6
 *    per log2(rho / 2), bilinear 14 more per log2(rho / 32), at most 28
 *    or 130 (33 and 128-131 ns a pixel measured in all at rho 5,000);
 *    trilinear samples the level that fits and adds none.
 * Beside the rows, the preparation of one band: the whole geometry is
 * clipped again, and a stroke's outline built again, for every band; a
 * round join or cap costs the points the stroker makes of it (its sides
 * per circle from the stroker's tolerance, raster/stroke.c); a mesh's
 * vertices are converted and its triangles set up and binned again, and
 * each triangle active in the band's rows set up for them again (2 us:
 * the most triangles active in a row count so in every band); an
 * image's quad mapped and set up again (COST_IMAGE); a
 * tessellation is made again, n log n in its n points plus the pairs of
 * its edges whose rows overlap (a bound on the crossings it must find),
 * at most what BAND_TESS_SCRATCH lets it do.
 *
 * A tessellation's work grows with its crossings (a random polygon of
 * 65,536 points has about 10^9), and so does its scratch, at no less than
 * one byte per 6 ns measured: every tessellation (TESSELLATE, which draws
 * nothing and is not split, and each band of a tessellating fill) may use
 * BAND_TESS_SCRATCH of scratch, no more, which ends the worst within
 * BAND_TURN_MAX (-E2BIG after 25-80 ms here).
 *
 * A draw whose preparation and rows cost at most BAND_BUDGET is drawn at
 * once. Otherwise its rows are cut into bands where their cost reaches
 * the budget left by the preparation (rows of unequal cost get unequal
 * bands; while the preparation is over half the budget, a band draws as
 * much as it prepares, so that the split at most doubles the work). A draw
 * that no split keeps within BAND_TURN_MAX a loop turn (one row and the
 * preparation cost more), or whose bands would cost more than
 * BAND_REQUEST_MAX in all, is refused before anything is drawn.
 */
#ifndef BAND_H
#define BAND_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "proto.h"
#include "raster.h"

/* The work of one loop turn: about 10 ms. */
#define BAND_BUDGET 10000000u
/* The rasterizer scratch a tessellation may use: it bounds its work (see above). */
#define BAND_TESS_SCRATCH (8u << 20)
/*
 * What a pixel a fill covers costs through a target (a stencil, a clip
 * mask, colour writes off): BAND_TARGET_ONE (2.0-2.2 ns measured on a
 * stencil of one value over 100 x 100 to 760 x 440) and BAND_TARGET_RUN
 * for each run of pixels of one coverage, stencil and clip mask value
 * (8-9 ns measured on runs of 2 to 8 pixels, 12 on runs of 1 or 2 at
 * random, 16 on runs of about 20 at random, 5.4 on runs of one pixel
 * each), at most BAND_TARGET_PIXEL in all (10 ns measured on runs of 1
 * or 2 pixels at random, 7.1 on alternating values, the most; 16 before
 * band.c decided whether to read a call's box on the pixels it charges
 * rather than a lower estimate of them, without which 14 charged a call
 * over runs less than one over a stencil of one value). band.c
 * charges a fill call BAND_TARGET_PIXEL for each pixel it may cover in
 * each row, or, where it reads the stencil and clip mask under the call's
 * box, the pixels and the runs: a pixel whose values there differ from
 * its left neighbour's, an edge's partial pixels, a row's first (test_band
 * holds both to the pixels and runs the rasterizer draws).
 */
#define BAND_TARGET_PIXEL 14
#define BAND_TARGET_ONE 3.0
#define BAND_TARGET_RUN 20
/*
 * Where the target's mask is replaced or intersected, each fill call
 * zeroes it over the whole clip outside the call's box (raster/target.c),
 * however little the call covers, even one of no point: band.c charges
 * every call each row of the clip BAND_MASK_ROW and each of its pixels
 * BAND_MASK_PIXEL more, BAND_MASK_PIXEL_FAR where the clip holds over
 * BAND_MASK_NEAR pixels (its mask no longer stays in the cache between
 * calls). Measured, 4,096 calls of no pixel: 2.0-4.1 ns a row of 16
 * columns; 0.0083-0.0119 ns a pixel of 800 x 480, 0.0086-0.012 of 4000 x
 * 64 to 1920 x 1080; 0.016 of 2560 x 1440 and 2600 x 2600. test_band
 * holds the charge to the bytes the rasterizer zeroes.
 */
#define BAND_MASK_ROW 4
#define BAND_MASK_PIXEL 0.012
#define BAND_MASK_PIXEL_FAR 0.02
#define BAND_MASK_NEAR (1u << 20)
/* Rasterizer scratch per point of a fill call, for refusing draws over the memory limit at once. */
#define BAND_BYTES_PER_POINT 256
/* The most one band may cost, a single row's included: about 100 ms. */
#define BAND_TURN_MAX (10 * (uint64_t)BAND_BUDGET)
/* The most all bands of a request may cost: about 10 s. */
#define BAND_REQUEST_MAX (1000 * (uint64_t)BAND_BUDGET)
/*
 * Bands are at least half the budget's rows or a whole row, and two
 * consecutive ones cost over that: so many at most, or the request is
 * over BAND_REQUEST_MAX.
 */
#define BAND_MAX_BANDS (4 * BAND_REQUEST_MAX / BAND_BUDGET + 2)

/*
 * Texture work outside the bands, in the same units (rasterbench cost),
 * each 1.4-1.9 times what it stands for here on a quiet machine (1.1-1.3
 * under the load of other work on both cores): a client's texel converted
 * (TEXTURE_DATA, a memfd texture's copy when it is made and at each
 * TEXTURE_DAMAGE) into memory the texture has just allocated, its pages
 * faulted in by the writing, by format (2.9, 2.7, 2.2-2.4 and 1.1 ns
 * measured for ARGB8888, premultiplied, RGB565 and A8); a texel scanned
 * where it is (a sealed in-place one's opacity, any in-place one's pages
 * faulted in); a page of a client's memfd read, which may be a hole the
 * kernel fills with a new zeroed page in the daemon's name (10-12 us
 * measured, the most a page costs; a page the client wrote costs a third
 * of that); a texel of a mip level, the mean of four texels of an even
 * level below (2.4 ns) or box filtered from up to nine of an odd one
 * (57 ns). textures.h carries this work out a part of rows at a time,
 * each part within what the loop turn has left of BAND_BUDGET by the
 * model (one row at least; smaller where earlier parts took longer than
 * the model said), and the client's later requests wait for it; a
 * client's batch of requests ends for the loop turn once such work and
 * the time of its draws pass BAND_BUDGET (session.c).
 */
#define BAND_COST_TEXEL_ARGB8888 4.3
#define BAND_COST_TEXEL_PREMUL 4.1
#define BAND_COST_TEXEL_RGB565 3.4
#define BAND_COST_TEXEL_A8 1.9
#define BAND_COST_TEXEL_SCAN 0.5
#define BAND_COST_PAGE 15000
#define BAND_COST_MIP_EVEN 3.6
#define BAND_COST_MIP_ODD 85

/*
 * Stripes. A band, or a draw done at once, whose rows cost at least
 * BAND_STRIPE_MIN and BAND_STRIPE_PREP times its preparation is cut in
 * BAND_STRIPES stripes of rows where the rows' cost is halved, each drawn
 * with a raster_ctx of its own by whichever thread is free (stripes.h).
 * Where the cut lies depends on the request and the band only, never on
 * the threads, so that every --threads draws the same pixels (--threads 1
 * draws the stripes one after the other). A stripe prepares the geometry
 * again, so a cut asks for rows well over that; a draw done at once that
 * the model skips as surely cheap is profiled for a cut only when its
 * geometry's box covers BAND_STRIPE_AREA pixels of the clip. No cut for a
 * draw through a target (its scratch surfaces are the layer's size), a
 * tessellating fill (its tessellation would be made in each stripe), or
 * one whose scratch, at BAND_BYTES_PER_POINT a point, would not fit in
 * the memory left BAND_STRIPES times.
 */
#define BAND_STRIPES 2u
#define BAND_STRIPE_MIN 500000u
#define BAND_STRIPE_PREP 8u
#define BAND_STRIPE_AREA (1u << 19)

struct band {
	struct raster_rect clip; /* the request's clip */
	int32_t stripe;		 /* the row where the rows being drawn are cut (band_next); 0: not */
	uint32_t count, next;	 /* bands planned, the next one; count 0: no draw in progress */
	bool waited;		 /* the loop turn since the last band was the others' */
	uint64_t spent_ns;	 /* CPU time of the bands drawn so far */
	uint32_t parts;		 /* each planned band is drawn in so many parts (band_took) */
	int32_t row;		 /* where the next part of the current planned band starts */
	uint16_t ends[BAND_MAX_BANDS]; /* each band's end, in rows from clip.y0 */
	uint16_t cuts[BAND_MAX_BANDS]; /* each band's stripes' cut (with count 0, the draw's), in
					  rows from clip.y0; 0: not cut */
};

/*
 * The cost of drawing req with style st, sampling through smp (NULL: no
 * texture; an IMAGE is profiled only with its sampler), into the
 * surface's clip: each
 * row's in rows[i] (row clip.y0 + i, where clip is the clip ∩ surface,
 * at most RASTER_MAX_DIM rows; rows has BAND_PROFILE_WORDS (rows + 1)
 * entries, the rest is scratch), in *prep that of preparing its geometry for one band, and in
 * *points the most points one fill call of it holds (a stroke's outline).
 * False for requests never split (nothing written).
 */
#define BAND_PROFILE_WORDS 4 /* rows' entries per row of the clip, and one more */
bool band_profile(const struct proto_request *req, const struct raster_style *st,
		  const struct raster_sampler *smp, const struct raster_surface *s, uint64_t *rows,
		  uint64_t *prep, double *points);

/*
 * Cut the rows of clip, of costs rows[] and preparation prep, into bands:
 * 0 and b set (split, or not: band_active), or -E2BIG when no split keeps
 * the draw within the bounds, and *why names the one it passes.
 */
int band_cut(struct band *b, struct raster_rect clip, const uint64_t *rows, uint64_t prep,
	     const char **why);

/*
 * Plan the draw of req (as proto_decode_request() gives it: int16
 * SEGMENTS' extent is read) with st into s: 0 (split when band_active; a draw
 * done at once has its stripes' cut in b->stripe),
 * -E2BIG (*why names the limit) or -ENOMEM. The row costs take 32 bytes
 * per row of the clip (512 KiB at most), freed before it returns; more
 * than room is -E2BIG, and so is a draw whose fill calls would need more
 * scratch than room, at BAND_BYTES_PER_POINT a point of geometry (the
 * rasterizer's clipped rings, edges and a stroke's outline: 160-210 bytes
 * a point measured on random fills, about 370 on wide round strokes).
 */
int band_plan(struct band *b, const struct proto_request *req, const struct raster_style *st,
	      const struct raster_sampler *smp, const struct raster_surface *s, size_t room,
	      const char **why);

static inline bool band_active(const struct band *b)
{
	return b->next < b->count;
}

/*
 * Whether this loop turn may draw the next band: every other turn is left
 * to the other clients, so that a frame sent during a band is composed and
 * answered right after it, not after the next one too.
 */
static inline bool band_turn(struct band *b)
{
	b->waited = !b->waited;
	return !b->waited;
}

/*
 * The clip of the next band, now counted as drawn; the last one ends the
 * split. A planned band is handed out in b->parts parts of equal rows.
 * b->stripe is set to its cut, a part's being its middle row.
 */
struct raster_rect band_next(struct band *b);

/*
 * Where the cost model was wrong: a band that took ns of CPU over
 * BAND_SPLIT_OVER has the planned bands after it drawn in twice as many
 * parts (at most BAND_MAX_PARTS), one under BAND_SPLIT_UNDER in half as
 * many; so a draw the model underrates (pixels where many crossing edges
 * meet, which the exact fill resolves one by one) keeps the other clients'
 * waits near the budget after its first bands, for more preparation in all.
 */
#define BAND_SPLIT_OVER (3 * (uint64_t)BAND_BUDGET)
#define BAND_SPLIT_UNDER ((uint64_t)BAND_BUDGET / 2)
#define BAND_MAX_PARTS 16u
void band_took(struct band *b, uint64_t ns);

/* Stop the split (a band failed). */
static inline void band_end(struct band *b)
{
	b->count = b->next = 0;
}

#endif
