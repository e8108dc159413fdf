/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "band.h"
#include "minmax.h"
#include "turns.h"

/*
 * What the rasterizer's steps cost, in band.h's units (measured on
 * 65,536-point requests and full-surface strokes, see band.h).
 */
#define COST_EDGE_ROW 40     /* an exact fill's edge in a row (a stroke's outline, a mesh's), */
#define COST_CELL 3	     /* and each further cell it visits there */
/*
 * An exact polygon's edge in a row (POLYGON, POLYGONS, each instant of a
 * MOTION), the pixels where edges meet apart: a star of 10 points over
 * 800 x 480, 1,300 edge rows, takes 0.009 ms more exact than aliased
 * (7 ns an edge row); strokes keep COST_EDGE_ROW (1,000 short exact
 * segments: 1.3 times the model's time at 40).
 */
#define COST_POLYGON_EDGE_ROW 30
/*
 * An aliased polygon's edge in a row, and a pixel an aliased or exact
 * polygon blends (strokes, tessellated fills and the supersampling modes
 * keep edge_row_cost and pixel_cost): a random polygon of 256 points over
 * 800 x 480, 41,000 edge rows, takes 0.32-0.35 ms (8 ns an edge row, its
 * pixels with it), fans of 256-16,384 points reversing their edges' order
 * 0.02-1.6 ms (1.3-2.2 times under by 14); a rectangle over most of the
 * layer 0.11 ns a pixel aliased, 0.14 exact.
 */
#define COST_POLYGON_EDGE_ROW_ALIASED 14
/*
 * That rate holds where a row's edges change order little. Each row the
 * aliased fill sorts its edges by insertion, up to SORTED_MOVES moves an
 * edge and SORTED_MOVES_ROW more, then sorts them again by their
 * crossings' bytes (raster/fill_aliased.c). A row of e edges crossing c
 * columns in all in a box of width w reorders about e c / w pairs (two
 * edges swap where their distance is under the difference of their
 * moves), COST_SORT_MOVE each up to the cap, and past it every edge
 * costs COST_SORT_RADIX more: a random polygon of 1,024 points in 60 x 60
 * or 790 x 60 (341 edges a row, every row past the cap) took 20-24 ns an
 * edge row, 0.95-1.07 of the model's time; one over 800 x 480 reorders
 * about 45 pairs a row of 85 edges, far under it. A POLYGON's call only
 * (each polygon of POLYGONS is sorted alone).
 */
#define COST_SORT_MOVE 2
#define COST_SORT_RADIX 8
#define SORTED_MOVES 4
#define SORTED_MOVES_ROW 64
#define COST_POLYGON_PIXEL 0.2
#define COST_PIXEL 0.25	     /* a pixel of a fill's box, blended */
#define COST_FILL_CALL 300   /* a fill call, set up (a 10 px trapezoid in all: 0.15-0.45 us) */
#define COST_FILL_COLUMN 8   /* a fill call through a target, per column of the clip */
/*
 * A polygon of POLYGONS, called in every band even when it holds no point
 * or its box misses the band (8 ns measured a call of no point)
 */
#define COST_POLYGON_CALL 16
/*
 * A fill call through a target, in every band (each band makes every
 * call, even one whose box misses its rows or holds no point): its checks,
 * scratch and apply step set up (290-520 ns measured for a call of no
 * pixel or of one, over clips of 16 to 16,000 columns).
 */
#define COST_TARGET_CALL 600
#define COST_FILL_POINT 150  /* a fill's point, clipped and converted */
#define COST_SORT 0.45	     /* a sampled fill's first sort of a band, per (edges in a row)^2 */
#define COST_STROKE_POINT 60 /* a stroke's point, joined and offset */
#define COST_STROKE_CALL 100 /* a stroke of its own (a segment) */
#define COST_ARC_POINT 25    /* a point of a round join or cap */
#define COST_HAIR_PIXEL 2    /* a pixel of an aliased hairline */
#define COST_HAIR_LINE 30    /* an aliased hairline, cut to the surface */
#define COST_FAR_CUT                                                                               \
	5000 /* a line or segment with an end beyond the guard box, cut exactly in each band */
#define COST_LONG_CALL 4000   /* a segment's fill call in each band, when it spans many of them */
#define COST_VERTEX 20	      /* a mesh vertex, converted in each band */
#define COST_TRIANGLE 60      /* a mesh triangle, set up and binned in each band */
#define COST_SHADE 0.1	      /* a pixel of a triangle's box: its owner, attributes and depth */
#define COST_MESH_ROW 10      /* a row of a triangle, walked */
#define COST_MESH_SETUP 600   /* a triangle set up for its strip, at its first row */
#define COST_MESH_SHADE 0.8   /* a pixel a triangle covers, shaded */
#define COST_TRIANGLE_AA 600  /* an antialiased triangle's share of its strip's outline */
#define COST_MESH_PIXEL 0.5   /* a pixel of the mesh's box: its mask resolved and blended */
#define COST_TESS_POINT 50    /* a tessellated point, per log2 of the points */
#define COST_TESS_PAIR 400    /* a pair of a tessellation's edges that share rows (may cross) */
#define TESS_EDGES 3	      /* a tessellating fill's edges in a row, per edge of the polygon */
/*
 * A triangle set up again in every band it is active in (its planes, its
 * outline's share, its walk started again): the most triangles active in
 * a row cost so much each in every band's preparation (a fan of 13,000 to
 * 52,425 slivers from a corner: 1.8-2.2 us a triangle in a band of one
 * row, about all of its time drawn whole).
 */
#define COST_MESH_BAND 2000
/* The most a tessellation does within BAND_TESS_SCRATCH (measured: 25-80 ms) */
#define TESS_WORK_MAX (8 * (uint64_t)BAND_BUDGET)

/*
 * Images and textured meshes, per pixel drawn (measured with rasterbench
 * cost on 800 x 480, each an upper bound of what it stands for within
 * about 1.2 to 2 times; see band.h).
 */
#define COST_IMAGE 500		    /* an image, its quad mapped and set up, in each band */
#define COST_COPY_PIXEL 0.2	    /* 1:1, opaque, SRC_OVER or SRC: a row copied (0.11-0.13 ns) */
#define COST_TEXEL_BLEND 0.35	    /* 1:1 otherwise: a texel blended (SRC_OVER 0.4 ns) */
#define COST_SCALED_NEAREST 1.6	    /* an axis-aligned image from tables of taps (0.8 ns) */
#define COST_SCALED_BILINEAR 5.5    /* the same, bilinear (2.9 ns) */
/*
 * and in a texture over FAR_BYTES, so much times the share of a cache line
 * (16 texels) a tap steps over, the most of its two axes: 1.1-1.6 ns a
 * line missed (a 4096 x 2048 texture at 5 texels a pixel, 16384 x 512 at 20)
 */
#define COST_SCALED_FAR 3
#define COST_TRILINEAR_MAGNIFIED 5 /* an image's trilinear sample that is bilinear (5 ns in all) */
/*
 * Texels a pixel steps over along one axis of a texture over FAR_BYTES
 * past which each of its taps is a cache line of its own (16 texels):
 * the image's far_near sample term then applies however little the other
 * axis is minified (16384 x 512 rotated over 800 x 480, 17.5 texels a
 * pixel along u and 0.55 along v, nearest: 7.1-7.5 ns a pixel measured,
 * 7 by the model without it).
 */
#define FAR_LINE 16
/*
 * A pixel an exact image's or mesh's outline crosses (per edge and row,
 * its columns there and two): the exact mask's cells, the pixel's nearest
 * triangle found where none holds its centre, sampled and blended alone
 * (a 4 px wide sliver across 800 x 480: 50-57 ns a pixel measured, SRC
 * and ADD blending it alone no dearer than SRC_OVER, where op_cost adds
 * 14 and 16: 2.5 times the time at 90; the supersampling modes' edges
 * cost more than this already).
 */
#define COST_OUTLINE_PIXEL 80
/*
 * A draw through a target (stencil, mask, colour writes off) captures its
 * coverage into scratch over its box, then applies it there (raster.h):
 * per pixel of each fill call's box, and of a mesh's or an image's, which
 * capture their colours too. The apply step takes a row as runs of pixels
 * that share their coverage, stencil and clip mask values, each run one
 * test, one stencil write and one span of the blend: a pixel covered
 * costs BAND_TARGET_ONE and a run BAND_TARGET_RUN (band.h; under an
 * operator, op_run_cost more a pixel and half its op_cost more a run:
 * runs of 1 to 3 pixels at random take 12-14 ns more a run under SCREEN
 * than under SRC_OVER, alternating values 15.5-16 ns more a pixel under
 * MULTIPLY and SCREEN), in a row at most BAND_TARGET_PIXEL (op_cost more)
 * a pixel of the box. Where what the target holds under a fill call is
 * not read (strokes, a fill call after one that may have written it, a
 * call whose box would cost more to read than it may save), each pixel
 * it may cover is charged as a run of its own, BAND_TARGET_PIXEL. Charged
 * per pixel of a mesh's or an image's box (COST_TARGET_COLOR), and of a
 * fill call's box or of the pixels it may cover (below). The larger of
 * the two bounds surely_cheap's pixels.
 */
#define COST_TARGET_COLOR 8
/*
 * A fill's pixels are charged so only where they may be covered: in each
 * row at most the pixels the triangles from its points' mean to each of
 * its edges reach there (every pixel of non-zero winding lies in one of
 * them), when they are fewer than its box's; the rest of its box is
 * scanned for fragments 32 pixels a step, 0.12-0.15 ns a pixel measured
 * (a sliver across 800 x 480), charged COST_TARGET_SCAN and the pixel's
 * capture (0.3 in all for a polygon).
 */
#define COST_TARGET_SCAN 0.1
/*
 * Reading the stencil and the clip mask under a fill call's box, 16
 * pixels a step (the model's own time, per pixel of the box: 0.9
 * instructions measured with callgrind, a star of 10 points through a
 * target 275,000 in all where 56,000 without): a call's box is read only
 * when that is at most a quarter of what its pixels charged as runs of
 * their own would cost beyond BAND_TARGET_ONE, and while a profile has
 * read no more than TARGET_READ_MAX times its clip's pixels in boxes
 * whose runs were too many to pay, and TARGET_READ_MOST pixels in all
 * (about 3 ms of profile: a batch of 1,000 trapezoids of 100 px reads
 * 2e7).
 */
#define COST_TARGET_READ 0.1
#define TARGET_READ_MAX 2
#define TARGET_READ_MOST ((double)(1u << 25))
/*
 * A fill call of a batch (POLYGONS) after calls that may write the stencil
 * or the clip mask reads what they leave: a value there differs from its
 * left neighbour's only where it did before the batch, or where an
 * earlier call's coverage does (its edges' partial pixels, one a row
 * aliased) or its box ends (the target is written pixel by pixel from
 * its old values and the coverage, over the call's box grown by a pixel).
 * So the call is charged, beside the runs read before the batch, those of
 * each earlier call whose box (grown by WRITTEN_PAD) meets its own: two
 * a row for the box's sides and each edge's in the rows where its pixels
 * lie in the call's columns, when these cost less than its pixels each a
 * run of its own (rasterbench cost through a target that increments:
 * 200 slivers along 700 px of a row 3.0 -> 1.8 ms by the model, 0.75
 * measured; 1,000 trapezoids of 10 px 10.0 -> 9.4, 4.0-4.4 measured; of
 * 100 px, piled 167 deep in each of 6 cells, their earlier edges more
 * than a later one's pixels: 197 -> 192, 41-63 measured). Past
 * WRITTEN_WORK box tests and edges (a few ms of profile) each pixel of
 * the later calls is a run of its own again.
 */
#define WRITTEN_PAD 2
#define WRITTEN_WORK (1u << 20)
/* A polygon's point under a motion's pose, transformed for a time sample (then clipped). */
#define COST_MOTION_POINT 20
/*
 * A pixel of an instant's box grown by a pixel, per time sample (each
 * instant's coverage drawn onto scratch over its own box, summed and
 * cleared there), and of the swept box once (the mean resolved and
 * blended): rasterbench cost's star of 10 points, its instants' boxes
 * some 20,500 pixels within a sweep of 69,000, takes 15 us an instant,
 * its fill included, where the model says 26 (it was 37 with this term
 * over the swept box), and about 1 ns a pixel of the sweep once.
 */
#define COST_MOTION_PIXEL 0.25
#define COST_MOTION_BLEND 3
/*
 * The exact fill of one polygon resolves each pixel where edges that are
 * not neighbours meet (raster/fill_overlap.c) over every edge piece of its
 * row, at most OVERLAP_PIECES of them (past that the pixel keeps its summed
 * coverage). With e edges in a row, each meets the others in about
 * (e - 2) * OVERLAP_SPAN / e of its pixels there (at most the box's width
 * w in all), so a row costs COST_OVERLAP * e * min(w, (e - 2) * OVERLAP_SPAN):
 * a random polygon of 256 points over 800 x 480 (85 edges a row) takes
 * 11 ms where the rest of the fill model says 2; a convex one nothing more.
 */
#define COST_OVERLAP 1.25
#define OVERLAP_SPAN 3
#define OVERLAP_PIECES 256
/*
 * A pixel holding k of those pieces is cut into about k^2 / 2 strips of
 * k steps each (past OVERLAP_SEGS pieces it keeps its summed coverage):
 * with e pieces in a row, at most e * min(e, OVERLAP_SEGS)^2 steps in
 * all, COST_OVERLAP_STEP each. An exact zigzag of 384 points 3 px wide
 * down 400 rows (26 pieces in each row's few pixels) takes 2.0 ms, where
 * the overlap term above gives 0.55: 0.24 a step, 0.36 charged.
 */
#define COST_OVERLAP_STEP 0.36
#define OVERLAP_SEGS 24
/*
 * Each piece ending inside the row is a part left of every pixel right
 * of it, two more events there stepped through all the pixel's parts: a
 * row of e pieces, d of them ending in it, resolves its min(w, (e - 2) *
 * OVERLAP_SPAN) pixels with about d / 2 such parts each, its events
 * qsorted (a pixel past OVERLAP_LEFT of them is aborted, so d counts up
 * to that: every pixel as if it held them all). The step term above
 * charges them per piece, not per pixel: random polygons of 256 points
 * in boxes of 30 x 30, 60 x 60 and 790 x 60 (17, 8.5 and 8.5 ends a row,
 * 4-6 us a resolved pixel in the smallest) were charged 0.76-0.94 of
 * their time. So each such pixel adds COST_OVERLAP_ENDS for each pair of
 * the row's ends not at one vertex, d (d - 2) (10 fitted the three boxes
 * at 1.3). Only a call of one contour of at most ENDS_POINTS pays it:
 * its rows of many pieces are those of a small box, where the pixels it
 * takes as resolved are (257-300 points in 30 x 30 were at 0.68-0.71);
 * a larger call's edges, or an outline of many contours (text, whose
 * pieces rarely meet), keep the terms above.
 */
#define COST_OVERLAP_ENDS 12
#define ENDS_POINTS 1024
/*
 * A piece's parts left of a pixel it crosses (or that end left of it in
 * the row) are resolved there too, up to OVERLAP_LEFT of them: a pixel of
 * m parts has about 2 m events and a strip of m steps for each, and a
 * piece across a column is two parts of its pixel (one left, one inside).
 * So each column a piece crosses in a row adds COST_OVERLAP_WIDE times
 * 2 m, m at most min(e, OVERLAP_LEFT) + min(e, OVERLAP_SEGS) for e pieces
 * in the row, and OVERLAP_COLUMN more for the pixel's own set-up and scan.
 * Edges nearly level make such pieces: polygons of 4 to 24 points
 * zigzagging 790 px across within one row took 58-193 ns a piece's column
 * (3.4 ms each of 24 points, 2.5 us a pixel of some 30 parts), where the
 * terms above gave 0.01-0.07 of it.
 */
#define COST_OVERLAP_WIDE 3
#define OVERLAP_LEFT 48
#define OVERLAP_COLUMN 16
/*
 * That bound takes every column as holding all of its row's pieces.
 * Where a fill call is one contour of at most PAIR_POINTS edges (and the
 * request's calls so far have had at most PAIR_WORK pairs of edges in
 * all, 10-30 ms of profile), each pair of its edges is charged instead in the rows
 * where their pieces may share a pixel (their x within their widths and
 * a pixel of each other, or either reaching outside the clip, whose side
 * the pieces then lie on), COST_PAIR for each column both cross there
 * (the narrower one's): a pixel of k pieces crossing it has k (k - 1) / 2
 * pairs and about 8 k^2 steps (k parts inside, as many left of it); a
 * pixel a piece does not cross is COST_OVERLAP_STEP's. Measured on the
 * zigzags across one row: 30-41 ns a pair and pixel.
 */
#define COST_PAIR 50
#define PAIR_POINTS 256
#define PAIR_WORK (1u << 19)
/*
 * The pieces of an exact fill's row are counted in pf->edges above this
 * bit, those of them that end inside the row (left parts of every pixel
 * right of them) below it; their columns in pf->cols, in PIECE_COLS of a
 * column.
 */
#define PIECE_SHIFT 32
#define PIECE_COLS 4.0
/*
 * A polygon of POLYGONS has its own pieces per row (each is filled
 * alone), counted over its rows while the request's polygons so far
 * have had at most OVERLAP_SCAN rows in all (the profile's steps); past
 * that each polygon's edges are charged in each row what one of its n
 * pieces could cost there. A convex polygon inside the clip
 * (turning one way by more than the fixed point's rounding, once round)
 * is one simple ring to the exact fill: nothing meets.
 */
#define OVERLAP_SCAN (1u << 22)
#define CONVEX_TURN 0x1p-6
/*
 * A fill call of one convex polygon inside the clip (polygon_convex; no
 * target, no tessellation) takes the rasterizer's convex paths: aliased,
 * the span walk of its two chains (raster/fill_convex.c: no edge table,
 * no sort), exact, the closed form of raster/fill_exact_convex.c (no
 * cells swept, a level edge nothing). Its points are converted without
 * clipping (in a band that cuts it, clipped by rows: 2-3 ns a point
 * more), its set-up is a few checks, and each edge in a row is stepped
 * (aliased) or its pixels there resolved (exact, COST_CELL a column:
 * 0.5-0.7 ns measured on slivers 0.05-1 px across lying along 700 px of
 * a row). Measured (1,000 small trapezoids, 200 quads of 1-400 columns
 * down 470 rows, slivers across the layer, polygons of 3-65,536 points):
 * a call of four points 85-100 ns aliased (100 a flat sliver's, its
 * edges 700 px across) and 160-200 exact, 12-16 ns a point beyond (32
 * exact, a 65,536-point circle); a row of two edges 4-7 ns aliased in a
 * trapezoid, up to 10-11 where each row's pixels are a cache line missed
 * (a sliver 2 px across the layer, the attack these bound: 16-21 before
 * the span walk fetched the row 4 below, 5-5.5 us for its 480 rows),
 * 22-33 exact (a column's pixels 0.14 more: the pixel term).
 */
#define COST_CONVEX_CALL 50
#define COST_CONVEX_POINT 15
#define COST_CONVEX_EDGE_ROW 7
#define COST_CONVEX_CALL_EXACT 80
#define COST_CONVEX_POINT_EXACT 40
#define COST_CONVEX_EDGE_ROW_EXACT 17
/*
 * A pixel an aliased convex fill call blends (its spans are runs of whole
 * pixels; exact ones keep COST_POLYGON_PIXEL): a rectangle over most of
 * 800 x 480 takes 0.084 ns a pixel (0.027-0.029 ms, edges included).
 */
#define COST_CONVEX_PIXEL 0.14

/* Textures over this many bytes miss the cache once minified on both axes. */
#define FAR_BYTES (1u << 20)

/* What a texel sample of a filter costs a pixel, on each path. */
struct sample_cost {
	double image;	  /* an image's general path, its texels in the texture */
	double mesh;	  /* a textured mesh's pixel, its texels in the texture */
	double wrapped;	  /* a textured mesh's pixel whose triangle reaches past 0 .. 1 */
	double far_slope; /* minified on both axes, per log2 of the texels a pixel steps over 2 */
	double far_most;  /* at most so much for that */
	double persp;	  /* perspective (W): the division and its derivatives */
	double far_near;  /* an image's sample of a texture over FAR_BYTES, minified at all */
	double far_knee;  /* and per log2 of the texels over FAR_KNEE (their lines miss more) */
};

/* Texels a pixel steps over past which a far tap's misses grow faster (far_knee). */
#define FAR_KNEE 32

/*
 * Nearest: perspective 3 (a trapezoid of a 64 x 64 texture over 800 x 480
 * takes 2.2-2.3 ms exact, 1.5 of it without: 2.5 ns a pixel), far_near
 * 4 (a square rotated over the layer from 4096 x 2048 took 1.8-2.1 ms on
 * a quiet machine, 4.3 under the others' load, its model 5.6 with 6.5);
 * a mesh's far taps 3.5 per log2(rho / 2), at most 28 (`rasterbench
 * cost`'s grid mesh over 800 x 480 from 4096 x 2048 repeated 2 to 1,024
 * times, exact: 6.7-7.2, 7.6, 8.2-9.3, 10-12.7, 10.4-10.8, 11-11.2 and
 * 11.2-12.9 ms at rho 8, 16, 33, 66, 131, 262-525 and more on a quiet
 * machine, the model 2.4-2.8 times that at rho 16 to 33 with 7.5 a log2;
 * 48 ns a pixel at rho 5,000 under the others' load).
 * Bilinear: far_near 3.5 (the rotated square from 4096 x 2048 took 2.3 ms
 * on a quiet machine, 5.0 at a load of 10, its model 5.8 with 5); 6 per
 * log2(rho / 2) and 14 more per log2(rho / FAR_KNEE), at most 130: the
 * same mesh took 8.9-9.5, 10.9-11.5, 12.8-13, 23.2-23.8, 33-34, 37,
 * 38-42, 42-49 and 44-50 ms at rho 8, 16, 33, 66, 131, 262, 525, 1,050
 * and more on a quiet machine (94-120 ns a pixel at rho 160, 128-160 past
 * 640 under load), the model 2.6-3.2 times that at rho 8 to 33 with 14
 * per log2(rho / 2) alone.
 */
static const struct sample_cost sample_costs[RASTER_FILTER_COUNT] = {
	[RASTER_FILTER_NEAREST] = {4, 12, 14, 3.5, 28, 3, 4, 0},
	[RASTER_FILTER_BILINEAR] = {5, 12, 17, 6, 130, 12, 3.5, 14},
	[RASTER_FILTER_TRILINEAR] = {40, 36, 60, 0, 0, 28, 0, 0},
};

/* Points of a round join or cap that do not grow with its turn: where it is clamped to the view. */
#define ARC_FIXED_POINTS 14

/* Requests of at most so many points may be drawn without a profile (surely_cheap). */
#define SURELY_CHEAP_POINTS 64

/* The refusals name the limit passed. */
#define WHY_ROW                                                                                    \
	"draw over the cost limit: its finest band (one row) takes over 100 ms (BAND_TURN_MAX)"
#define WHY_REQUEST "draw over the cost limit: over 10 s in all (BAND_REQUEST_MAX)"

/* An earlier fill call of a batch through a target it may write: its box (grown), its points. */
struct written_call {
	double box[4];
	size_t k;
	uint32_t n;
};

/* Columns [lo, hi) of a row: those a fill call may cover in a block of rows (call_extents). */
struct extent {
	int32_t lo, hi;
};

/* The difference array of the clip's row costs. */
struct profile {
	struct raster_rect clip;
	uint64_t *d;	 /* clip height + 1 entries */
	uint64_t *edges; /* the same, counting a sampled fill's edges per row */
	uint64_t *cols;	 /* the same, an exact fill's pieces' columns (PIECE_COLS) */
	uint64_t *runs;	 /* the same, the runs a fill call's edges start through a target */
	double edge_row; /* a sampled fill's edge in a row; 0: exact cells */
	double edge_exact; /* an exact fill's edge in a row (COST_EDGE_ROW, COST_POLYGON_EDGE_ROW) */
	double pixel;	 /* a pixel of a fill's box */
	double convex_pixel; /* and of a convex fill call's (COST_CONVEX_*) */
	double target;	 /* what a target adds to a pixel of a fill call's box (0: no target) */
	/*
	 * Through a target, a fill call's price of a pixel as a run of its own
	 * (BAND_TARGET_PIXEL) and, where its box is read, of a pixel and a run;
	 * reads: the calls' boxes may be read (nothing written yet that a
	 * later call reads: writes, a call may write the stencil or the clip
	 * mask), read_left the pixels that may still be read in boxes not
	 * read after all, read_most in all; the rows read.
	 */
	double target_worst, target_one, target_run;
	bool reads, writes;
	bool clears; /* each fill call zeroes the mask over the clip outside its box */
	double read_left, read_most;
	double call_runs; /* what the runs its edges start cost the fill call in all */
	/*
	 * a batch's fill calls so far that may have written the target, read
	 * from wpts (NULL: none kept, nothing written is read), and the box
	 * tests and edges left to read them (WRITTEN_WORK)
	 */
	struct written_call *written;
	uint32_t nwritten;
	double written_work;
	const struct proto_points *wpts;
	enum proto_coords wenc;
	const uint8_t *stencil, *clip_mask;
	size_t stencil_stride, mask_stride;
	/*
	 * the fill call whose box may be read: req's contours [call_c0,
	 * call_c1), their points from call_k on (call NULL: none known, its
	 * whole box read); ext (clip height entries, NULL: none) the columns
	 * it may cover in each block of rows, found when it is read
	 */
	const struct proto_request *call;
	uint32_t call_c0, call_c1;
	size_t call_k;
	struct extent *ext;
	bool aliased; /* an edge in a row starts one run, not its partial pixels' */
	uint64_t prep;
	double points, call_points; /* the fill call's points so far, the most of any call */
	double edge_weight;	    /* a fill's edge counts so many times (tessellated fills) */
	double triangle;	    /* a mesh triangle's outline work over its rows (antialiased) */
	bool overlap;		    /* an exact fill of one polygon: its edges counted per row */
	bool reorders;		    /* an aliased POLYGON: its edges' columns counted per row */
	double overlap_w;	    /* the width of its box in the clip */
	double overlap_n;	    /* a polygon of POLYGONS not counted: its edges, each charged alone */
	double scanned;		    /* the rows of POLYGONS' polygons counted so far */
	double paired;		    /* the pairs of edges charged so far (PAIR_WORK) */
	bool pairs;		    /* the current fill call's pairs are charged: no COST_OVERLAP_WIDE */
	bool paired_rows;	    /* the rows counted last are one contour's (COST_OVERLAP_ENDS) */
	bool convex;		    /* the current fill call is one convex polygon (COST_CONVEX_*) */
	bool convex_path;	    /* convex fill calls take their own paths: aliased or exact, plain */
	bool sparse;		    /* a fill's pixels cost only where it covers (aliased or exact, plain) */
	const struct raster_sampler *smp; /* the texture sampled, or NULL */
	/* what the blend operator adds to a pixel blended on its own, and in a run */
	double op, op_run;
	double edge_px; /* what each pixel an edge crosses adds (partial coverage blended alone) */
};

/* A fill call's geometry is complete: its points are what its scratch grows with. */
static void call_end(struct profile *pf)
{
	pf->call_points = max_d(pf->call_points, pf->points);
	pf->points = 0;
}

/*
 * floor and ceil of x for |x| < 2^63 (a clip's coordinates, a cost clamped
 * to 2^52), whose truncation to an integer is exact: the same values as
 * floor() and ceil(), in a few instructions where those take some twenty
 * without SSE4.1.
 */
static inline double floor_clip(double x)
{
	double t = (double)(int64_t)x;

	return t - (t > x);
}

static inline double ceil_clip(double x)
{
	double t = (double)(int64_t)x;

	return t + (t < x);
}

/*
 * The rows [y0, y1] of the clip, floor(y0) and floor(y1) clamped to its
 * rows: *lo > *hi when none. The ends are clamped before their floor,
 * which is the same (the clip's ends are whole) and keeps them in
 * floor_clip's range.
 */
static inline void clip_rows(const struct profile *pf, double y0, double y1, double *lo, double *hi)
{
	double c0 = pf->clip.y0, c1 = pf->clip.y1 - 1.0;

	*lo = floor_clip(min_d(max_d(y0, c0), c1 + 1));
	*hi = floor_clip(max_d(min_d(y1, c1), c0 - 1));
}

/*
 * Add cost to each of the rows [y0, y1] of the clip (clamped; none if
 * outside); a cost of at most 0 adds nothing, as its ceil would.
 */
static void add_rows_to(const struct profile *pf, uint64_t *d, double y0, double y1, double cost)
{
	double lo, hi, cc = min_d(cost, 0x1p52);
	uint64_t c = cc > 0 ? (uint64_t)ceil_clip(cc) : 0;

	clip_rows(pf, y0, y1, &lo, &hi);
	if (!(lo <= hi) || c == 0)
		return;
	d[(int32_t)lo - pf->clip.y0] += c;
	d[(int32_t)hi - pf->clip.y0 + 1] -= c;
}

/* The same, into the profile's rows. */
static void add_rows(struct profile *pf, double y0, double y1, double cost)
{
	add_rows_to(pf, pf->d, y0, y1, cost);
}

/*
 * How a fill's edges cost under an AA mode: an edge in a row (its sub-rows'
 * crossings and their sorting, measured on random polygons), 0 for the
 * exact fill's cells.
 */
static double edge_row_cost(enum raster_aa aa)
{
	static const double cost[RASTER_AA_COUNT] = {
		[RASTER_AA_NONE] = 30,	       [RASTER_AA_GRID2] = 250,	   [RASTER_AA_GRID4] = 250,
		[RASTER_AA_GRID8] = 550,       [RASTER_AA_GRID16] = 1600,  [RASTER_AA_JITTER] = 750,
		[RASTER_AA_STOCHASTIC] = 1100, [RASTER_AA_ADAPTIVE] = 550,
	};

	return (unsigned)aa < RASTER_AA_COUNT ? cost[aa] : 1600;
}

/* A pixel of a fill's box: blended, and counted on each sub-row of a sampled fill. */
static double pixel_cost(enum raster_aa aa)
{
	static const double rows[RASTER_AA_COUNT] = {
		[RASTER_AA_GRID2] = 2,	      [RASTER_AA_GRID4] = 4,  [RASTER_AA_GRID8] = 8,
		[RASTER_AA_GRID16] = 16,      [RASTER_AA_JITTER] = 4, [RASTER_AA_STOCHASTIC] = 16,
		[RASTER_AA_ADAPTIVE] = 2 + 8,
	};

	return COST_PIXEL * (1 + ((unsigned)aa < RASTER_AA_COUNT ? rows[aa] : 16) * 2);
}

/* What a blend operator adds to a pixel blended on its own (blend_op_pixel), over SRC_OVER. */
static double op_cost(enum raster_blend op)
{
	static const double cost[RASTER_BLEND_COUNT] = {
		[RASTER_BLEND_SRC] = 14,      [RASTER_BLEND_ADD] = 16,
		[RASTER_BLEND_MULTIPLY] = 21, [RASTER_BLEND_SCREEN] = 22,
		[RASTER_BLEND_DST_OUT] = 16,
	};

	return (unsigned)op < RASTER_BLEND_COUNT ? cost[op] : 22;
}

/*
 * What it adds to a pixel of a fill's box (exact or aliased: its runs
 * eight at a time, its edge pixels four at a time), over SRC_OVER:
 * measured on a rectangle over most of the layer, MULTIPLY 0.27-0.32 ns,
 * SCREEN 0.21-0.30, DST_OUT 0.11-0.17 more a pixel, ADD none, SRC 0.05
 * less (its runs stored, not blended: 0.09 ns a pixel exact, 0.105-0.14
 * under SRC_OVER); at 0.3, 0.25 and 0.15 the exact rectangle under
 * MULTIPLY came to 1.0 at a load of 9.
 */
static double op_fill_cost(enum raster_blend op)
{
	static const double cost[RASTER_BLEND_COUNT] = {
		[RASTER_BLEND_SRC] = -0.06,
		[RASTER_BLEND_MULTIPLY] = 0.4,
		[RASTER_BLEND_SCREEN] = 0.35,
		[RASTER_BLEND_DST_OUT] = 0.2,
	};

	return (unsigned)op < RASTER_BLEND_COUNT ? cost[op] : 0.3;
}

/*
 * What it adds to a pixel of a run of colours (textures, images) at full
 * coverage, blended four at a time (blend_op_pixels); a pixel of partial
 * coverage there is blended on its own (op_cost).
 */
static double op_run_cost(enum raster_blend op)
{
	static const double cost[RASTER_BLEND_COUNT] = {
		[RASTER_BLEND_SRC] = 0.6,      [RASTER_BLEND_ADD] = 0.4,
		[RASTER_BLEND_MULTIPLY] = 1.3, [RASTER_BLEND_SCREEN] = 0.6,
		[RASTER_BLEND_DST_OUT] = 0.6,
	};

	return (unsigned)op < RASTER_BLEND_COUNT ? cost[op] : 1.3;
}

/*
 * A pixel of an image's general path (its quad drawn as a textured mesh of
 * two triangles) under an AA mode, its sample and operator apart: the
 * supersampling modes resolve more samples of the mask per pixel.
 */
static double image_aa_cost(enum raster_aa aa)
{
	static const double cost[RASTER_AA_COUNT] = {
		[RASTER_AA_NONE] = 3,	 [RASTER_AA_EXACT] = 3,	      [RASTER_AA_GRID2] = 4.5,
		[RASTER_AA_GRID4] = 6,	 [RASTER_AA_GRID8] = 9.5,     [RASTER_AA_GRID16] = 14.5,
		[RASTER_AA_JITTER] = 6.5, [RASTER_AA_STOCHASTIC] = 15.5, [RASTER_AA_ADAPTIVE] = 11.5,
	};

	return (unsigned)aa < RASTER_AA_COUNT ? cost[aa] : 18;
}

static const struct sample_cost *filter_cost(const struct raster_sampler *smp)
{
	return &sample_costs[(unsigned)smp->filter < RASTER_FILTER_COUNT ? smp->filter
									 : RASTER_FILTER_TRILINEAR];
}

/* Whether t is over FAR_BYTES: its taps miss the cache once minified. */
static bool far_texture(const struct raster_texture *t)
{
	return 4 * (uint64_t)t->stride * (uint64_t)t->height > FAR_BYTES;
}

/*
 * What a sample of smp adds once minified so that a pixel steps rho
 * texels on both of the texture's axes (no texel of a cache line is used
 * twice), in a texture over FAR_BYTES; trilinear samples the level that
 * fits the step and adds nothing. NaN costs the most.
 */
static double far_cost(const struct raster_sampler *smp, double rho)
{
	const struct sample_cost *c = filter_cost(smp);

	if (!far_texture(smp->texture) || rho <= 2)
		return 0;
	return rho > 2 ? min_d(c->far_slope * log2(rho / 2) +
				       (rho > FAR_KNEE ? c->far_knee * log2(rho / FAR_KNEE) : 0),
			       c->far_most)
		       : c->far_most;
}

/* The widest a pixel's sample of smp may cost on a textured mesh (surely_cheap). */
static double mesh_sample_most(const struct raster_sampler *smp)
{
	const struct sample_cost *c = filter_cost(smp);

	return c->wrapped + c->far_most + c->persp;
}

/* n more edges in each of the rows [y0, y1] of a sampled fill. */
static void add_count(struct profile *pf, double y0, double y1, uint64_t n)
{
	double lo, hi;

	clip_rows(pf, y0, y1, &lo, &hi);
	if (!(lo <= hi))
		return;
	pf->edges[(int32_t)lo - pf->clip.y0] += n;
	pf->edges[(int32_t)hi - pf->clip.y0 + 1] -= n;
}

/* What pieces across cols columns in all add where e pieces share their row (COST_OVERLAP_WIDE). */
static double overlap_wide(double e, double cols)
{
	double parts = min_d(e, OVERLAP_LEFT) + min_d(e, OVERLAP_SEGS);

	return COST_OVERLAP_WIDE * (2 * parts + OVERLAP_COLUMN) * cols;
}

/* What the ends of e pieces (e > 2), d of them, add to their row's pixels in a box of width w. */
static double overlap_ends(double e, double d, double w)
{
	double ends = min_d(d, OVERLAP_LEFT);

	return ends > 2 ? COST_OVERLAP_ENDS * min_d(w, (e - 2) * OVERLAP_SPAN) * ends * (ends - 2)
			: 0;
}

/*
 * What an exact fill's row of e pieces across cols columns in all adds
 * for the pixels where they meet (COST_OVERLAP, COST_OVERLAP_STEP,
 * COST_OVERLAP_WIDE), ends of them ending inside the row, in a box of
 * width w; paired, a call of one contour of at most ENDS_POINTS (the
 * ends' term is theirs). Past OVERLAP_PIECES no pixel is resolved beyond its pieces'
 * scan.
 */
static double overlap_cost(double e, double ends, double w, double cols, bool paired)
{
	double n = min_d(e, OVERLAP_PIECES), k = min_d(n, OVERLAP_SEGS);
	double m = k + min_d(ends, OVERLAP_LEFT);

	if (!(n > 2))
		return 0;
	return COST_OVERLAP * n * min_d(w, (n - 2) * OVERLAP_SPAN) + COST_OVERLAP_STEP * n * m * m +
	       (e <= OVERLAP_PIECES ? overlap_wide(n, cols) + (paired ? overlap_ends(n, ends, w) : 0)
				    : 0);
}

/* The same of a row's counts in pf->edges and pf->cols. */
static uint64_t overlap_row(uint64_t count, uint64_t cols, double w, bool paired)
{
	return (uint64_t)overlap_cost((double)(count >> PIECE_SHIFT),
				      (double)(count & (((uint64_t)1 << PIECE_SHIFT) - 1)), w,
				      (double)cols / PIECE_COLS, paired);
}

/*
 * What one piece across cols columns may add where at most n pieces
 * share its row: a row's overlap_cost grows faster than its pieces, so
 * the share of one of min(n, OVERLAP_PIECES) bounds its share of fewer.
 */
static double overlap_piece(double n, double w, double cols)
{
	double m = min_d(n, OVERLAP_PIECES);

	return n > 2 ? overlap_cost(m, n, w, 0, false) / m + overlap_wide(n, cols) : 0;
}

/*
 * What an aliased fill's row of e edges crossing cols columns in all in a
 * box of width w adds for reordering them (COST_SORT_MOVE, COST_SORT_RADIX).
 */
static double reorder_row(double e, double cols, double w)
{
	double pairs = e * cols / w, most = SORTED_MOVES * e + SORTED_MOVES_ROW;

	return pairs > most ? COST_SORT_MOVE * most + COST_SORT_RADIX * e : COST_SORT_MOVE * pairs;
}

/*
 * An exact fill's edge (not level) over the rows [y0, y1] of the clip, a
 * piece of cols columns in each: counted, with its ends inside a row.
 */
static void add_pieces(struct profile *pf, double y0, double y1, uint64_t cols)
{
	double lo, hi;
	int32_t a, b;

	clip_rows(pf, y0, y1, &lo, &hi);
	if (!(lo <= hi))
		return;
	a = (int32_t)lo - pf->clip.y0, b = (int32_t)hi - pf->clip.y0;
	add_count(pf, y0, y1, (uint64_t)1 << PIECE_SHIFT);
	pf->cols[a] += cols;
	pf->cols[b + 1] -= cols;
	/* an end inside its row: a piece less than the row high (one, both ends in one row) */
	if (y0 != lo || (a == b && y1 != floor(y1)))
		pf->edges[a]++, pf->edges[a + 1]--;
	if (a != b && y1 != floor(y1))
		pf->edges[b]++, pf->edges[b + 1]--;
}

/*
 * An edge a -> b of a fill: in each row it crosses inside the clip, its
 * cells there (its columns inside the clip over those rows, plus one), or
 * a crossing per sub-row.
 */
static void add_edge(struct profile *pf, struct raster_point a, struct raster_point b)
{
	double ylo = max_d(min_d(a.y, b.y), pf->clip.y0), yhi = min_d(max_d(a.y, b.y), pf->clip.y1);
	double dy = b.y - a.y, rows, cols, xa, xb, wide;

	if (!(ylo <= yhi) || yhi == pf->clip.y0)
		return;
	rows = max_d(ceil_clip(yhi) - floor_clip(ylo), 1);
	xa = dy == 0 ? a.x : a.x + (b.x - a.x) * ((ylo - a.y) / dy);
	xb = dy == 0 ? b.x : a.x + (b.x - a.x) * ((yhi - a.y) / dy);
	xa = max_d(min_d(xa, pf->clip.x1), pf->clip.x0);
	xb = max_d(min_d(xb, pf->clip.x1), pf->clip.x0);
	cols = xa > xb ? xa - xb : xb - xa;
	if (pf->edge_px > 0)
		add_rows(pf, ylo, yhi, (cols / rows + 2) * pf->edge_px);
	/*
	 * through a target read, the runs it starts in a row: its crossing,
	 * antialiased its partial pixels (as many as its columns in a whole row)
	 */
	if (pf->reads) {
		double run = min_d((pf->aliased ? 1
						 : (dy != 0 ? min_d(cols, fabs((b.x - a.x) / dy)) : cols) + 2) *
					   pf->target_run,
				   0x1p52);

		add_rows_to(pf, pf->runs, ylo, yhi, run);
		pf->call_runs += ceil_clip(run) * (floor_clip(yhi) - floor_clip(ylo) + 1);
	}
	/* a convex polygon's edge: the rows whose samples or cells it crosses; a level one none */
	if (pf->convex && dy != 0)
		add_rows(pf, ylo, ceil_clip(yhi) - 1,
			 pf->edge_row > 0 ? COST_CONVEX_EDGE_ROW
					  : COST_CONVEX_EDGE_ROW_EXACT + cols / rows * COST_CELL);
	if (pf->convex)
		return;
	if (pf->edge_row > 0) {
		add_rows(pf, ylo, yhi, pf->edge_row * pf->edge_weight);
		add_count(pf, ylo, yhi, (uint64_t)pf->edge_weight);
		if (pf->reorders && dy != 0)
			add_rows_to(pf, pf->cols, ylo, yhi, cols / rows * PIECE_COLS);
		return;
	}
	/* a level edge makes no piece, but its cells are checked against the others' */
	wide = dy == 0 || pf->pairs ? 0 : cols / rows;
	if (pf->overlap && dy != 0)
		add_pieces(pf, ylo, yhi, (uint64_t)(wide * PIECE_COLS));
	else if (pf->overlap)
		add_count(pf, ylo, yhi, (uint64_t)1 << PIECE_SHIFT);
	else if (pf->overlap_n > 0)
		add_rows(pf, ylo, yhi, overlap_piece(pf->overlap_n, pf->overlap_w, wide));
	add_rows(pf, ylo, yhi, (pf->edge_exact + cols / rows * COST_CELL) * pf->edge_weight);
}

/*
 * What a fill call costs beside its edges and pixels: its set-up; through
 * a target, its capture's scratch over the clip's width (where the mask is
 * zeroed over the clip, target_calls charges that instead).
 */
static double call_cost(const struct profile *pf)
{
	if (pf->target > 0)
		return pf->clears ? 0 : COST_FILL_COLUMN * ((double)pf->clip.x1 - pf->clip.x0);
	if (pf->convex)
		return pf->edge_row > 0 ? COST_CONVEX_CALL : COST_CONVEX_CALL_EXACT;
	return COST_FILL_CALL;
}

/*
 * The pixels of a fill's box [x0, x1] x [y0, y1] in each of its rows at
 * per_px each, and the call's set-up.
 */
static void add_box_px(struct profile *pf, double x0, double y0, double x1, double y1,
		       double per_px)
{
	double w = min_d(x1, pf->clip.x1) - max_d(x0, pf->clip.x0);
	double rows = min_d(y1, pf->clip.y1) - max_d(y0, pf->clip.y0) + 1;

	if (w >= 0 && rows >= 1)
		add_rows(pf, y0, y1, (w + 2) * per_px + call_cost(pf) / rows);
}

/* The same, every pixel of the box blended, and through a target charged as covered. */
static void add_box(struct profile *pf, double x0, double y0, double x1, double y1)
{
	add_box_px(pf, x0, y0, x1, y1, pf->pixel + pf->target);
}

/* What a target adds over the box [x0, x1] x [y0, y1] of a draw, per pixel per_px. */
static void add_target_box(struct profile *pf, double x0, double y0, double x1, double y1,
			   double per_px)
{
	double w = min_d(x1, pf->clip.x1) - max_d(x0, pf->clip.x0);

	if (pf->target > 0 && w >= 0)
		add_rows(pf, y0, y1, (w + 2) * per_px);
}

/*
 * The pixels x of (x0, x1) whose stencil value s[x] or clip mask value
 * m[x] (NULL: none) is not pixel x - 1's: each starts a run of the apply
 * step. SSE2: 16 pixels a step, the lanes that differ counted in bytes
 * (at most 255 steps before they are summed); else a word of 8 a step.
 */
#ifdef __SSE2__
static __m128i lanes_same(const uint8_t *v, int32_t x)
{
	__m128i a, b;

	memcpy(&a, v + x, sizeof(a));
	memcpy(&b, v + x - 1, sizeof(b));
	return _mm_cmpeq_epi8(a, b);
}

static uint64_t row_changes(const uint8_t *s, const uint8_t *m, int32_t x0, int32_t x1)
{
	const uint8_t *a = s ? s : m, *b = m ? m : s;
	__m128i zero = _mm_setzero_si128(), all = _mm_set1_epi8(-1), total = zero;
	uint64_t n, lanes[2];
	int32_t x = x0 + 1;

	if (!a)
		return 0;
	while (x + 16 <= x1) {
		int32_t end = x + 16 * ((x1 - x) / 16 < 255 ? (x1 - x) / 16 : 255);
		__m128i count = zero;

		for (; x < end; x += 16)
			count = _mm_sub_epi8(count, _mm_xor_si128(_mm_and_si128(lanes_same(a, x),
										 lanes_same(b, x)),
								  all));
		total = _mm_add_epi64(total, _mm_sad_epu8(count, zero));
	}
	memcpy(lanes, &total, sizeof(lanes));
	n = lanes[0] + lanes[1];
	/* the last pixels as the row's last 16, those before x dropped */
	if (x < x1 && x1 >= 17) {
		uint32_t differ = ~(uint32_t)_mm_movemask_epi8(
					  _mm_and_si128(lanes_same(a, x1 - 16), lanes_same(b, x1 - 16))) &
				  0xffff;

		return n + (uint64_t)__builtin_popcount(differ >> (x - (x1 - 16)));
	}
	for (; x < x1; x++)
		n += a[x] != a[x - 1] || b[x] != b[x - 1];
	return n;
}
#else
/* The bytes of t that are not 0. */
static uint64_t bytes_set(uint64_t t)
{
	t |= t >> 4;
	t |= t >> 2;
	t |= t >> 1;
	return ((t & 0x0101010101010101u) * 0x0101010101010101u) >> 56;
}

/* The 8 bytes at p, as a word. */
static uint64_t word_at(const uint8_t *p)
{
	uint64_t v;

	memcpy(&v, p, sizeof(v));
	return v;
}

static uint64_t row_changes(const uint8_t *s, const uint8_t *m, int32_t x0, int32_t x1)
{
	uint64_t n = 0;
	int32_t x = x0 + 1;

	for (; x + 8 <= x1; x += 8)
		n += bytes_set((s ? word_at(s + x) ^ word_at(s + x - 1) : 0) |
			       (m ? word_at(m + x) ^ word_at(m + x - 1) : 0));
	for (; x < x1; x++)
		n += (s && s[x] != s[x - 1]) || (m && m[x] != m[x - 1]);
	return n;
}
#endif

/*
 * The pixels a fill's box [x0, x1] x [y0, y1] may touch inside the clip:
 * columns [*c0, *c1) and rows [*r0, *r1]; 0 when none (its ends clamped
 * to the clip first: an empty box is infinite, a point may be NaN).
 */
static double box_pixels(const struct profile *pf, const double box[4], int32_t *c0, int32_t *c1,
			 double *r0, double *r1)
{
	double x0 = floor_clip(min_d(max_d(box[0], pf->clip.x0), pf->clip.x1));
	double x1 = floor_clip(max_d(min_d(box[2], pf->clip.x1 - 1.0), pf->clip.x0 - 1.0)) + 1;

	clip_rows(pf, box[1], box[3], r0, r1);
	if (!(x0 < x1) || !(*r0 <= *r1))
		return 0;
	*c0 = (int32_t)x0, *c1 = (int32_t)x1;
	return (x1 - x0) * (*r1 - *r0 + 1);
}

static struct raster_point rpt(struct proto_point64 p)
{
	return (struct raster_point){p.x, p.y};
}

/*
 * Points within EXTENT_COORD of the origin keep an edge's x in a row
 * exact to far below a pixel; the rasterizer's rounding of a point moves
 * an edge by far less than EXTENT_ROUND (at most 1/512 px).
 */
#define EXTENT_COORD 0x1p24
#define EXTENT_ROUND 0.015625

/* The edge from the e-th point of contour i (its first point j from pf->call_k) to the next. */
static void call_edge(const struct profile *pf, uint32_t i, uint32_t j, uint32_t e,
		      struct raster_point *a, struct raster_point *b)
{
	const struct proto_points *p = pf->call->u.polygon.pts;
	enum proto_coords enc = proto_request_coords(pf->call);
	uint32_t n = pf->call->u.polygon.counts[i];

	*a = rpt(proto_points_get(p, enc, pf->call_k + j + e));
	*b = rpt(proto_points_get(p, enc, pf->call_k + j + (e + 1 == n ? 0 : e + 1)));
}

/*
 * Edge a -> b's columns in the rows between heights y0 and y1 (its x
 * there, grown by EXTENT_ROUND and a pixel each side), into ext.
 */
static void extent_grow(struct extent *ext, struct raster_point a, struct raster_point b, double y0,
			double y1, int32_t c0, int32_t c1)
{
	double lo = min_d(a.y, b.y), hi = max_d(a.y, b.y), xa = a.x, xb = b.x;
	double ya = min_d(max_d(y0 - EXTENT_ROUND, lo), hi),
	       yb = max_d(min_d(y1 + EXTENT_ROUND, hi), lo);

	if (a.y != b.y) {
		xa = a.x + (b.x - a.x) * ((ya - a.y) / (b.y - a.y));
		xb = a.x + (b.x - a.x) * ((yb - a.y) / (b.y - a.y));
	}
	ext->lo = (int32_t)max_d(min_d(ext->lo, floor_clip(min_d(xa, xb)) - 1), c0);
	ext->hi = (int32_t)min_d(max_d(ext->hi, floor_clip(max_d(xa, xb)) + 2), c1);
}

/*
 * The columns of [c0, c1) the fill call pf->call may cover in each block
 * of 2^*shift rows from row r0 to r1 of the clip, into pf->ext: a pixel
 * of non-zero winding lies between the leftmost and the rightmost of the
 * edges' points in its row (a ray each way from it crosses an edge), the
 * rows grown by EXTENT_ROUND and the columns by a pixel each side for the
 * rounding of the points. The blocks are the fewest rows for which the
 * edges' blocks are at most a sixteenth of the box's pixels (the work of
 * reading them). Whether they were found: not without pf->ext or when a
 * point is not finite or far out.
 */
static bool call_extents(struct profile *pf, int32_t c0, int32_t c1, double r0, double r1,
			 int *shift)
{
	double spans = 0, edges = 0, most = (c1 - c0) * (r1 - r0 + 1) / 16;
	struct raster_point a, b;

	if (!pf->call || !pf->ext)
		return false;
	for (uint32_t i = pf->call_c0, j = 0; i < pf->call_c1; j += pf->call->u.polygon.counts[i++])
		for (uint32_t e = 0; e < pf->call->u.polygon.counts[i]; e++, edges++) {
			call_edge(pf, i, j, e, &a, &b);
			if (!(fabs(a.x) <= EXTENT_COORD && fabs(a.y) <= EXTENT_COORD))
				return false;
			spans += max_d(min_d(max_d(a.y, b.y), r1) - max_d(min_d(a.y, b.y), r0), 0) +
				 3;
		}
	for (*shift = 0; *shift < 16 && spans / (1 << *shift) + 2 * edges > most; (*shift)++)
		;
	if (*shift == 16)
		return false;
	for (int32_t k = 0; k <= ((int32_t)(r1 - r0) >> *shift); k++)
		pf->ext[k] = (struct extent){c1, c0};
	for (uint32_t i = pf->call_c0, j = 0; i < pf->call_c1; j += pf->call->u.polygon.counts[i++])
		for (uint32_t e = 0; e < pf->call->u.polygon.counts[i]; e++) {
			double lo, hi;

			call_edge(pf, i, j, e, &a, &b);
			lo = floor_clip(max_d(min_d(a.y, b.y) - EXTENT_ROUND, r0));
			hi = floor_clip(min_d(max_d(a.y, b.y) + EXTENT_ROUND, r1));
			if (!(lo <= r1 && hi >= r0))
				continue;
			for (int32_t k = (int32_t)(max_d(lo, r0) - r0) >> *shift;
			     k <= ((int32_t)(min_d(hi, r1) - r0) >> *shift); k++)
				extent_grow(&pf->ext[k], a, b, r0 + (double)(k << *shift),
					    r0 + (double)((k + 1) << *shift), c0, c1);
		}
	return true;
}

/*
 * What the runs the stencil and clip mask start in each row of a fill
 * call's box cost it: one for each pixel whose values there differ from
 * its left neighbour's, and the row's first, each row at most its pixels
 * charged as runs of their own, where the call may cover them when that
 * is known (call_extents: the apply step skips the pixels of no
 * coverage); added to the call's runs (pf->runs, beside those its edges
 * start), their sum returned.
 */
static double target_runs(struct profile *pf, const double box[4])
{
	int32_t c0, c1, shift = 0;
	double r0, r1, sum = 0;
	bool known;

	if (!(box_pixels(pf, box, &c0, &c1, &r0, &r1) > 0))
		return 0;
	known = call_extents(pf, c0, c1, r0, r1, &shift);
	for (double y = r0; y <= r1; y++) {
		size_t r = (size_t)y;
		const uint8_t *s = pf->stencil ? pf->stencil + r * pf->stencil_stride : NULL;
		const uint8_t *m = pf->clip_mask ? pf->clip_mask + r * pf->mask_stride : NULL;
		struct extent x =
			known ? pf->ext[(int32_t)(y - r0) >> shift] : (struct extent){c0, c1};
		double runs = x.lo < x.hi ? (double)(row_changes(s, m, x.lo, x.hi) + 1) : 0;
		double c = min_d(runs * pf->target_run,
				 (x.hi - x.lo) * (pf->target_worst - pf->target_one));

		add_rows_to(pf, pf->runs, y, y, c);
		sum += c;
	}
	return sum;
}

/* run more in each of the rows [y0, y1] of the clip for a fill call's runs (pf->runs): their sum. */
static double add_runs(struct profile *pf, double y0, double y1, double run)
{
	double lo, hi, c;

	if (!(run >= 0))
		return INFINITY;
	c = ceil_clip(min_d(run, 0x1p52));
	clip_rows(pf, y0, y1, &lo, &hi);
	if (!(lo <= hi))
		return 0;
	add_rows_to(pf, pf->runs, lo, hi, c);
	return c * (hi - lo + 1);
}

/*
 * The runs an earlier call's edge a -> b may leave in a later call's box
 * bx[4] (grown), charged in the rows of box[4] (the call's runs lie in
 * its box's rows): in each row where its pixels may lie within the box's
 * columns, one aliased, else its partial pixels there (add_edge's); their
 * sum.
 */
static double written_edge(struct profile *pf, struct raster_point a, struct raster_point b,
			   const double bx[4], const double box[4])
{
	double dy = b.y - a.y, slope = dy != 0 ? (b.x - a.x) / dy : 0, reach = fabs(slope) + 1;
	double y0 = max_d(min_d(a.y, b.y), box[1]), y1 = min_d(max_d(a.y, b.y), box[3]);
	double cols = min_d(fabs(b.x - a.x), bx[2] - bx[0]);

	if (!(max_d(a.x, b.x) >= bx[0] - 1 && min_d(a.x, b.x) <= bx[2] + 1))
		return isnan(a.x + b.x) ? INFINITY : 0;
	if (slope != 0 && fabs(slope) < 0x1p40) {
		/* the rows where x lies within a row's reach of the columns */
		double ta = a.y + (bx[0] - reach - a.x) / slope, tb = a.y + (bx[2] + reach - a.x) / slope;

		y0 = max_d(y0, min_d(ta, tb) - 1);
		y1 = min_d(y1, max_d(ta, tb) + 1);
	}
	if (!(y0 <= y1))
		return isnan(y0 + y1) ? INFINITY : 0;
	return add_runs(pf, y0, y1,
			(pf->aliased ? 1 : (dy != 0 ? min_d(cols, fabs(slope)) : cols) + 2) *
				pf->target_run);
}

/*
 * The runs the batch's earlier calls may have left under a fill call's box
 * (WRITTEN_PAD's comment), added to pf->runs: their sum, or INFINITY past
 * WRITTEN_WORK (nothing written is read after it).
 */
static double written_runs(struct profile *pf, const double box[4])
{
	double bx[4] = {box[0] - WRITTEN_PAD, box[1] - WRITTEN_PAD, box[2] + WRITTEN_PAD,
			box[3] + WRITTEN_PAD};
	double sum = 0;

	pf->written_work -= pf->nwritten;
	for (uint32_t i = 0; i < pf->nwritten && pf->written_work >= 0 && sum < INFINITY; i++) {
		const struct written_call *c = &pf->written[i];
		const double *cb = c->box;

		if (!(cb[0] <= bx[2] && cb[2] >= bx[0] && cb[1] <= bx[3] && cb[3] >= bx[1]))
			continue;
		pf->written_work -= c->n;
		sum += add_runs(pf, max_d(cb[1], box[1]), min_d(cb[3], box[3]), 2 * pf->target_run);
		for (uint32_t e = 0; e < c->n && pf->written_work >= 0; e++)
			sum += written_edge(pf, rpt(proto_points_get(pf->wpts, pf->wenc, c->k + e)),
					    rpt(proto_points_get(pf->wpts, pf->wenc,
								 c->k + (e + 1 == c->n ? 0 : e + 1))),
					    bx, box);
	}
	return pf->written_work >= 0 && !isnan(sum) ? sum : INFINITY;
}

/*
 * Whether what the target holds under a fill call's box is read, where
 * its pixels charged as runs of their own would be px: when reading it
 * costs at most a quarter of what it may save (COST_TARGET_READ) and its
 * runs cost less than that; its pixels' price in pf->target either way.
 */
static bool target_reads(struct profile *pf, const double box[4], double px)
{
	int32_t c0, c1;
	double r0, r1, area = pf->reads ? box_pixels(pf, box, &c0, &c1, &r0, &r1) : 0;
	double save = px * (pf->target_worst - pf->target_one), runs;
	bool read = area > 0 && area <= pf->read_left && area <= pf->read_most &&
		    4 * COST_TARGET_READ * area <= save && pf->call_runs < save;

	if (read) {
		pf->read_most -= area;
		runs = pf->call_runs + target_runs(pf, box);
		read = runs < save && (!pf->nwritten || runs + written_runs(pf, box) < save);
		pf->read_left -= read ? 0 : area;
	}
	pf->target = read ? pf->target_one : pf->target_worst;
	return read;
}

/*
 * A read fill call's runs added to the rows of its box: the stencil's and
 * clip mask's, and its edges'.
 */
static void add_target_runs(struct profile *pf, const double box[4])
{
	double r0, r1;

	clip_rows(pf, box[1], box[3], &r0, &r1);
	for (int32_t i = (int32_t)r0 - pf->clip.y0; r0 <= r1 && i <= (int32_t)r1 - pf->clip.y0 + 1;
	     i++)
		pf->d[i] += pf->runs[i];
}

/*
 * A fill call through a target is done: after one that may write what the
 * target holds, the next calls' pixels are charged as runs of their own,
 * unless the batch's calls are kept (written_runs).
 */
static void target_call_end(struct profile *pf, const double box[4])
{
	double r0, r1;

	clip_rows(pf, box[1], box[3], &r0, &r1);
	for (int32_t i = (int32_t)r0 - pf->clip.y0;
	     pf->target_worst > 0 && r0 <= r1 && i <= (int32_t)r1 - pf->clip.y0 + 1; i++)
		pf->runs[i] = 0;
	pf->call_runs = 0;
	pf->call = NULL;
	pf->reads = pf->reads && (!pf->writes || (pf->written && pf->written_work >= 0));
	pf->target = pf->target_worst;
}

/*
 * A fill call's box, every pixel charged as covered; through a target read
 * where it pays, decided on the pixels add_box charges (its whole rows).
 */
static void add_call_whole(struct profile *pf, const double box[4])
{
	double w = min_d(box[2], pf->clip.x1) - max_d(box[0], pf->clip.x0), r0, r1;
	bool read;

	clip_rows(pf, box[1], box[3], &r0, &r1);
	read = target_reads(pf, box, r0 <= r1 && w >= 0 ? (w + 2) * (r1 - r0 + 1) : 0);

	add_box(pf, box[0], box[1], box[2], box[3]);
	if (read)
		add_target_runs(pf, box);
	target_call_end(pf, box);
}

/* The width of the convex polygon p[0, n) at height y (-Inf outside it). */
static double width_at(const struct raster_point *p, int n, double y)
{
	double x0 = INFINITY, x1 = -INFINITY;

	for (int i = 0; i < n; i++) {
		struct raster_point a = p[i], b = p[(i + 1) % n];
		double x;

		if (!(y >= min_d(a.y, b.y) && y <= max_d(a.y, b.y)))
			continue;
		if (a.y == b.y) {
			x0 = min_d(x0, min_d(a.x, b.x));
			x1 = max_d(x1, max_d(a.x, b.x));
			continue;
		}
		x = a.x + (b.x - a.x) * ((y - a.y) / (b.y - a.y));
		x0 = min_d(x0, x);
		x1 = max_d(x1, x);
	}
	return x1 - x0;
}

/* Parts of rows each slab of a convex polygon is costed in (add_convex). */
#define CONVEX_PARTS 4

/*
 * The pixels the convex polygon p[0, n) (n <= 4) covers in each row of the
 * clip, at per_px each. Between consecutive corners' heights its width is
 * linear, so each such slab is cut into up to CONVEX_PARTS parts of whole
 * rows, each costed at its wider end (at most the clip's width and the
 * polygon's box in it), two pixels more for the antialiased edges; with
 * reach, the pixels it reaches there rather than its area: so many more as
 * the slab's slower side moves by within a row (where both sides lean the
 * same way its reach in a row is the width at one end and that; leaning
 * apart, the wider end's width). The pixels so charged returned (per_px
 * 0: nothing added).
 */
static double add_convex_reach(struct profile *pf, const struct raster_point *p, int n,
			       double per_px, bool reach)
{
	double ys[4], x0 = INFINITY, x1 = -INFINITY, most, px = 0;

	for (int i = 0; i < n; i++) {
		double y = p[i].y;
		int j = i;

		for (; j > 0 && ys[j - 1] > y; j--)
			ys[j] = ys[j - 1];
		ys[j] = y;
		x0 = min_d(x0, p[i].x);
		x1 = max_d(x1, p[i].x);
	}
	most = min_d(x1, pf->clip.x1) - max_d(x0, pf->clip.x0);
	if (!(most >= 0) || !(per_px >= 0))
		return 0;
	for (int i = 0; i + 1 < n; i++) {
		double ya = max_d(ys[i], pf->clip.y0), yb = min_d(ys[i + 1], pf->clip.y1);
		double r0 = floor(ya), rows = ceil(yb) - r0, slant = INFINITY;
		int parts = rows < CONVEX_PARTS ? 1 : CONVEX_PARTS;

		/* the sides spanning the slab (two, the polygon being convex) */
		for (int e = 0; reach && e < n; e++) {
			struct raster_point a = p[e], b = p[(e + 1) % n];

			if (min_d(a.y, b.y) <= ys[i] && max_d(a.y, b.y) >= ys[i + 1] && a.y != b.y)
				slant = min_d(slant, fabs((b.x - a.x) / (b.y - a.y)));
		}
		slant = reach ? min_d(slant, 0x1p40) : 0;
		for (int k = 0; ya < yb && k < parts; k++) {
			double rs = r0 + floor(rows * k / parts),
			       re = r0 + floor(rows * (k + 1) / parts);
			double w =
				max_d(width_at(p, n, max_d(ya, rs)), width_at(p, n, min_d(yb, re)));

			if (re > rs) {
				add_rows(pf, rs, re - 1, (min_d(w + slant, most) + 2) * per_px);
				px += (min_d(w + slant, most) + 2) * (re - rs);
			}
		}
	}
	return px;
}

/* The pixels it covers in each row (images, meshes). */
static void add_convex(struct profile *pf, const struct raster_point *p, int n, double per_px)
{
	add_convex_reach(pf, p, n, per_px, false);
}

/* The box of points so far, box[4]: grown by p. */
static void grow_box(double box[4], struct proto_point64 p)
{
	box[0] = min_d(box[0], p.x);
	box[1] = min_d(box[1], p.y);
	box[2] = max_d(box[2], p.x);
	box[3] = max_d(box[3], p.y);
}

#define NO_BOX                                                                                     \
	{                                                                                          \
		INFINITY, INFINITY, -INFINITY, -INFINITY                                           \
	}

/* At least what add_convex_reach adds to a row of the triangle t for its slant. */
static double triangle_slant(const struct raster_point t[3])
{
	double slant = 0;

	for (int i = 0; i < 3; i++) {
		double dx = t[(i + 1) % 3].x - t[i].x, dy = t[(i + 1) % 3].y - t[i].y;

		if (dy != 0)
			slant = max_d(slant, min_d(fabs(dx / dy), 0x1p40));
	}
	return slant;
}

/*
 * The most pixels a convex (aliased: monotone) ring of the n points of p
 * from k on, in the box box[4] of width w, covers in a row: where every
 * point lies on the box's top or bottom (a trapezoid of level sides, a
 * triangle with one) its width is linear between them, at most the wider
 * of the two; else w.
 */
static double ring_width(const struct proto_points *p, enum proto_coords enc, size_t k, uint32_t n,
			 const double box[4], double w)
{
	double top[2] = {INFINITY, -INFINITY}, bottom[2] = {INFINITY, -INFINITY};

	for (uint32_t e = 0; e < n; e++) {
		struct proto_point64 a = proto_points_get(p, enc, k + e);
		double *span = a.y == box[1] ? top : a.y == box[3] ? bottom : NULL;

		if (!span)
			return w;
		span[0] = min_d(span[0], a.x);
		span[1] = max_d(span[1], a.x);
	}
	return min_d(w, max_d(top[1] - top[0], bottom[1] - bottom[0]));
}

/*
 * A fill call's box, its contours [c0, c1) of req (their points from k
 * on) in the box box[4]. Where it is less, the pixels its edges'
 * triangles from its points' mean reach in each row (they bound the
 * pixels of non-zero winding in every row) are charged as covered:
 * through a target at its pixel, the box blended into scratch and scanned
 * (COST_TARGET_SCAN's comment); plain, aliased or exact, blended, the
 * rest of the box nothing, the spans and cells of those fills lying where
 * they cover (a star of 10 points over 800 x 480 covers 35 % of its box:
 * 0.017 ms aliased, 0.027 exact, where its box's pixels alone were charged
 * 0.046).
 */
static void add_call_box(struct profile *pf, const struct proto_request *req, uint32_t c0,
			 uint32_t c1, size_t k, const double box[4])
{
	const struct proto_points *p = req->u.polygon.pts;
	const uint32_t *counts = req->u.polygon.counts;
	enum proto_coords enc = proto_request_coords(req);
	double w = min_d(box[2], pf->clip.x1) - max_d(box[0], pf->clip.x0);
	double rows = min_d(box[3], pf->clip.y1) - max_d(box[1], pf->clip.y0) + 1;
	double cx = 0, cy = 0, n = 0, fan = 0, reach = 0;
	struct raster_point t[3];
	bool read = false;

	if (pf->convex && w >= 0 && rows >= 1) {
		add_rows(pf, box[1], box[3],
			 (ring_width(p, enc, k, counts[c0], box, w) + 2) * pf->convex_pixel +
				 call_cost(pf) / rows);
		return;
	}
	for (uint32_t i = c0, j = 0; (pf->target > 0 || pf->sparse) && i < c1; j += counts[i++])
		for (uint32_t e = 0; e < counts[i]; e++, n++) {
			struct proto_point64 a = proto_points_get(p, enc, k + j + e);

			cx += a.x, cy += a.y;
		}
	if (!(n > 0 && w >= 0 && rows >= 1)) {
		add_call_whole(pf, box);
		return;
	}
	t[0] = (struct raster_point){cx / n, cy / n};
	pf->call = req, pf->call_c0 = c0, pf->call_c1 = c1, pf->call_k = k;
	/*
	 * twice over the edges: what the triangles would cost (a quick bound
	 * against the box, and the pixels the second pass charges, on which
	 * reading the target is decided), then (when less) the cost
	 */
	for (int pass = 0; pass < 2; pass++) {
		for (uint32_t i = c0, j = 0; i < c1; j += counts[i++])
			for (uint32_t e = 0; e < counts[i]; e++) {
				double tb[4] = NO_BOX, tw, tr, slant;

				t[1] = rpt(proto_points_get(p, enc, k + j + e));
				t[2] = rpt(proto_points_get(p, enc,
							    k + j + (e + 1 == counts[i] ? 0 : e + 1)));
				if (pass) {
					add_convex_reach(pf, t, 3,
							 pf->target > 0 ? pf->target : pf->pixel, true);
					continue;
				}
				slant = triangle_slant(t);
				for (int v = 0; v < 3; v++)
					grow_box(tb, (struct proto_point64){t[v].x, t[v].y});
				tw = min_d(tb[2], pf->clip.x1) - max_d(tb[0], pf->clip.x0);
				tr = min_d(tb[3], pf->clip.y1) - max_d(tb[1], pf->clip.y0) + 1;
				reach += add_convex_reach(pf, t, 3, 0, true);
				if (tw >= 0 && tr >= 1)
					fan += min_d(fabs((t[1].x - t[0].x) * (t[2].y - t[0].y) -
							  (t[2].x - t[0].x) * (t[1].y - t[0].y)) /
								     2 +
							     (slant + 2) * tr,
						     (tw + 2) * tr);
			}
		if (!pass && !(fan < (w + 2) * rows)) {
			add_call_whole(pf, box);
			return;
		}
		if (!pass)
			read = target_reads(pf, box, reach);
	}
	add_box_px(pf, box[0], box[1], box[2], box[3],
		   pf->target > 0 ? pf->pixel + COST_TARGET_SCAN : 0);
	if (read)
		add_target_runs(pf, box);
	target_call_end(pf, box);
}

/*
 * The pixels where an exact fill's edges meet (overlap_row), from the
 * pieces counted in the rows [y0, y1] of the clip (clamped) since they
 * were last cleared, in a box of width w: added to those rows, their
 * counts cleared.
 */
static void add_overlap(struct profile *pf, double w, double y0, double y1)
{
	double lo, hi;
	uint64_t count = 0, cols = 0, c = 0;

	clip_rows(pf, y0, y1, &lo, &hi);
	if (!(lo <= hi))
		return;
	/* the cost changes only where the counts do: a run of equal rows is one range */
	for (int32_t i = (int32_t)lo - pf->clip.y0; i <= (int32_t)hi - pf->clip.y0; i++) {
		if (!pf->edges[i] && !pf->cols[i])
			continue;
		count += pf->edges[i];
		cols += pf->cols[i];
		pf->edges[i] = pf->cols[i] = 0;
		pf->d[i] -= c;
		c = overlap_row(count, cols, w, pf->paired_rows);
		pf->d[i] += c;
	}
	pf->d[(int32_t)hi - pf->clip.y0 + 1] -= c;
	pf->edges[(int32_t)hi - pf->clip.y0 + 1] = pf->cols[(int32_t)hi - pf->clip.y0 + 1] = 0;
}

/* An edge as pair_profile sees it: its rows, x at its top, slope, half its width in a row. */
struct pair_edge {
	double y0, y1, x0, slope, half;
	bool out; /* reaching outside the clip's columns */
};

static struct pair_edge pair_edge(struct raster_point a, struct raster_point b,
				  struct raster_rect clip)
{
	struct raster_point t = a.y < b.y ? a : b, u = a.y < b.y ? b : a;
	double dy = u.y - t.y, slope = dy > 0 ? (u.x - t.x) / dy : 0;

	return (struct pair_edge){
		t.y, u.y, t.x, slope,
		dy > 0 ? min_d(fabs(slope), RASTER_MAX_DIM) / 2 : min_d(fabs(u.x - t.x), RASTER_MAX_DIM) / 2,
		min_d(a.x, b.x) < clip.x0 || max_d(a.x, b.x) > clip.x1};
}

/* The pair of edges e and f: COST_PAIR for each pixel they may share in each row where they may. */
static void add_pair(struct profile *pf, const struct pair_edge *e, const struct pair_edge *f)
{
	double ya = max_d(e->y0, f->y0), yb = min_d(e->y1, f->y1);
	double d = e->half + f->half + 1, shared = 2 * min_d(e->half, f->half);
	double gap = e->x0 + e->slope * (ya - e->y0) - f->x0 - f->slope * (ya - f->y0);
	double ds = e->slope - f->slope, lo = ya, hi = yb;

	if (!(ya <= yb) || !(shared > 0))
		return;
	if (!e->out && !f->out && fabs(ds) * (yb - ya) > 0x1p-20) {
		/* gap + ds (y - ya) within d of 0 */
		double t0 = (-d - gap) / ds, t1 = (d - gap) / ds;

		lo = max_d(ya, ya + min_d(t0, t1) - 1);
		hi = min_d(yb, ya + max_d(t0, t1) + 1);
	} else if (!e->out && !f->out && fabs(gap) > d + fabs(ds) * (yb - ya)) {
		return;
	}
	add_rows(pf, lo, hi, COST_PAIR * min_d(shared, pf->overlap_w + 2));
}

/* Whether n more edges' pairs may be charged (PAIR_POINTS, PAIR_WORK): counted if so. */
static bool pairs_fit(struct profile *pf, uint32_t n)
{
	double pairs = (double)n * (n - 1) / 2;

	if (n > PAIR_POINTS || pf->paired + pairs > PAIR_WORK)
		return false;
	pf->paired += pairs;
	return true;
}

/* The pairs of the n (<= PAIR_POINTS) edges of the ring q, each charged where they may meet. */
static void pair_ring(struct profile *pf, const struct raster_point *q, uint32_t n)
{
	struct pair_edge e[PAIR_POINTS];

	for (uint32_t i = 0; i < n; i++)
		e[i] = pair_edge(q[i], q[(i + 1) % n], pf->clip);
	for (uint32_t i = 0; i < n; i++)
		for (uint32_t j = i + 1; j < n; j++)
			add_pair(pf, &e[i], &e[j]);
}

/*
 * The pairs of the n edges of the points of p from k on (one contour),
 * each charged where they may meet (COST_PAIR); whether they were.
 */
static bool pair_profile(struct profile *pf, const struct proto_points *p, enum proto_coords enc,
			 size_t k, uint32_t n)
{
	struct raster_point q[PAIR_POINTS];

	if (!pairs_fit(pf, n))
		return false;
	for (uint32_t i = 0; i < n; i++)
		q[i] = rpt(proto_points_get(p, enc, k + i));
	pair_ring(pf, q, n);
	return true;
}

/*
 * Whether the n points of p from k on are a convex polygon surely inside
 * box[4] (the clip), as the exact fill will find it: every turn the same
 * way by more than CONVEX_TURN of its edges' lengths, and each axis
 * changing direction at most twice around it (no pentagram).
 */
static bool polygon_convex(const struct proto_points *p, enum proto_coords enc, size_t k,
			   uint32_t n, const double box[4], struct raster_rect clip)
{
	struct raster_turns xs = {0}, ys = {0};
	struct proto_point64 a, b;
	int turn = 0;

	if (n < 3 || !(box[0] >= clip.x0 + 1 && box[2] <= clip.x1 - 1 && box[1] >= clip.y0 + 1 &&
		       box[3] <= clip.y1 - 1))
		return false;
	a = proto_points_get(p, enc, k);
	b = proto_points_get(p, enc, k + 1);
	/* each point read once: a, b and c the turn's three, moved on a point a step */
	for (uint32_t i = 0; i < n; i++) {
		struct proto_point64 c = proto_points_get(p, enc, k + (i + 2) % n);
		double ux = b.x - a.x, uy = b.y - a.y, wx = c.x - b.x, wy = c.y - b.y;
		double cross = ux * wy - uy * wx;

		if (!(fabs(cross) > CONVEX_TURN * (fabs(ux) + fabs(uy) + fabs(wx) + fabs(wy))) ||
		    (turn && (cross > 0 ? 1 : -1) != turn))
			return false;
		turn = cross > 0 ? 1 : -1;
		raster_turns_step(&xs, (ux > 0) - (ux < 0));
		raster_turns_step(&ys, (uy > 0) - (uy < 0));
		a = b;
		b = c;
	}
	return raster_turns_closed(&xs) <= 2 && raster_turns_closed(&ys) <= 2;
}

/*
 * Whether the n points of p from k on are one ring inside box[4] (the
 * clip, borders included: not clipped) whose y changes direction exactly
 * twice, as the aliased span walk takes it (raster/fill_convex.c): the
 * rounding to fixed point keeps the order of the y, so the ring it
 * converts is so too (or level, drawing nothing).
 */
static bool polygon_monotone(const struct proto_points *p, enum proto_coords enc, size_t k,
			     uint32_t n, const double box[4], struct raster_rect clip)
{
	struct raster_turns ys = {0};
	double y0;

	if (n < 3 || !(box[0] >= clip.x0 && box[2] <= clip.x1 && box[1] >= clip.y0 &&
		       box[3] <= clip.y1))
		return false;
	y0 = proto_points_get(p, enc, k).y;
	/* a third change tells a ring that is not monotone (a star) apart early */
	for (uint32_t i = 0; i < n && ys.changes <= 2; i++) {
		double y1 = proto_points_get(p, enc, k + (i + 1 == n ? 0 : i + 1)).y;

		raster_turns_step(&ys, (y1 > y0) - (y1 < y0));
		y0 = y1;
	}
	return raster_turns_closed(&ys) == 2;
}

/*
 * How the edges of a polygon of POLYGONS in the box box[4], n of them,
 * are charged for the pixels where they meet (OVERLAP_SCAN): none when
 * nothing of it meets in the clip; counted over its rows; or each edge
 * alone.
 */
static void polygon_overlap(struct profile *pf, const double box[4], uint32_t n, bool convex)
{
	double w = min_d(box[2], pf->clip.x1) - max_d(box[0], pf->clip.x0);
	double rows = min_d(box[3], pf->clip.y1) - max_d(box[1], pf->clip.y0) + 1;

	if (!(w >= 0 && rows >= 1) || n < 3 || convex)
		return;
	pf->overlap_w = max_d(w, 1);
	pf->scanned += rows;
	if (pf->scanned <= OVERLAP_SCAN)
		pf->overlap = true;
	else
		pf->overlap_n = n;
}

/* What a point of the current fill call costs to prepare (COST_FILL_POINT, COST_CONVEX_*). */
static uint64_t point_cost(const struct profile *pf)
{
	if (!pf->convex)
		return COST_FILL_POINT;
	return pf->edge_row > 0 ? COST_CONVEX_POINT : COST_CONVEX_POINT_EXACT;
}

/* The closed contours of a fill: one edge from each point to the next; one box per call. */
static void fill_profile(struct profile *pf, const struct proto_request *req)
{
	const struct proto_points *p = req->u.polygon.pts;
	const uint32_t *counts = req->u.polygon.counts;
	bool each = req->opcode == PROTO_POLYGONS;
	enum proto_coords enc = proto_request_coords(req);
	uint32_t nc = req->u.polygon.ncontours;
	double all[4] = NO_BOX;
	bool exact = pf->edge_row == 0 && pf->edge_weight == 1;

	pf->overlap = !each && exact;
	pf->written = each && pf->reads && pf->writes ? malloc(nc * sizeof(*pf->written)) : NULL;
	pf->wpts = p, pf->wenc = enc, pf->written_work = WRITTEN_WORK;
	pf->ext = pf->reads && pf->target_worst > 0
			  ? malloc((size_t)(pf->clip.y1 - pf->clip.y0) * sizeof(*pf->ext))
			  : NULL;
	if (each)
		pf->prep += (uint64_t)nc * COST_POLYGON_CALL;
	for (size_t i = 0, k = 0; i < nc; k += counts[i++]) {
		double box[4] = NO_BOX;
		bool convex;

		for (uint32_t j = 0; j < counts[i]; j++)
			grow_box(each ? box : all, proto_points_get(p, enc, k + j));
		convex = (each || nc == 1) && exact &&
			 polygon_convex(p, enc, k, counts[i], each ? box : all, pf->clip);
		pf->convex = pf->convex_path &&
			     (exact ? convex
				    : (each || nc == 1) && polygon_monotone(p, enc, k, counts[i],
									    each ? box : all, pf->clip));
		if (each && exact)
			polygon_overlap(pf, box, counts[i], convex);
		else if (exact && nc == 1)
			pf->overlap = !convex;
		if (!each)
			pf->overlap_w =
				max_d(min_d(all[2], pf->clip.x1) - max_d(all[0], pf->clip.x0), 1);
		/* one contour whose edges may meet: its pairs in place of its wide pieces */
		pf->pairs = (pf->overlap || pf->overlap_n > 0) &&
			    (each || req->u.polygon.ncontours == 1) &&
			    pair_profile(pf, p, enc, k, counts[i]);
		pf->paired_rows = (each || req->u.polygon.ncontours == 1) && counts[i] <= ENDS_POINTS;
		for (uint32_t j = 0; j < counts[i]; j++)
			add_edge(pf, rpt(proto_points_get(p, enc, k + j)),
				 rpt(proto_points_get(p, enc,
						      k + (j + 1 == counts[i] ? 0 : j + 1))));
		if (pf->overlap && each)
			add_overlap(pf, pf->overlap_w, box[1], box[3]);
		pf->overlap = pf->overlap && !each;
		pf->overlap_n = 0;
		pf->pairs = false;
		pf->points += counts[i];
		pf->prep += (uint64_t)counts[i] * point_cost(pf);
		if (each)
			call_end(pf);
		if (each && counts[i] >= 3)
			add_call_box(pf, req, i, i + 1, k, box);
		/* what it may write (its box, even a call of no area writes the masks there) */
		if (pf->written && counts[i])
			pf->written[pf->nwritten++] = (struct written_call){
				{box[0] - WRITTEN_PAD, box[1] - WRITTEN_PAD, box[2] + WRITTEN_PAD,
				 box[3] + WRITTEN_PAD},
				k,
				counts[i]};
		pf->convex = pf->convex && !each;
	}
	free(pf->written);
	pf->written = NULL;
	pf->nwritten = 0;
	if (!each)
		add_call_box(pf, req, 0, nc, 0, all);
	free(pf->ext);
	pf->ext = NULL;
	pf->convex = false;
	pf->overlap_w = max_d(min_d(all[2], pf->clip.x1) - max_d(all[0], pf->clip.x0), 1);
	call_end(pf);
}

/* A stroke of some width: what its outline is made of, and where it is built. */
struct pen {
	double hw;	   /* half width */
	double cap_points; /* of a round cap or a half-turn join, as the stroker makes them */
	double guard[4]; /* the surface grown by the reach: joins and caps outside are not built */
	double view[4];	 /* the surface grown by 2 px: arcs wholly inside are flattened, not clamped
			  */
	bool round_join, round_cap;
	bool hairline; /* aliased, 1 px: by pixels, not by an outline */
};

static struct pen pen_make(const struct raster_style *st, const struct raster_surface *s)
{
	double hw = max_d(raster_style_half_width(st), 0.5);
	double reach = min_d(hw * max_d(st->miter_limit, M_SQRT2) + 2, 0x1p30);
	struct pen pen = {
		.hw = min_d(hw, 0x1p40),
		.cap_points = raster_stroke_arc_points(st, s, M_PI),
		.guard = {-reach, -reach, s->width + reach, s->height + reach},
		.view = {-2, -2, s->width + 2, s->height + 2},
		.round_join = st->join == RASTER_JOIN_ROUND,
		.round_cap = st->cap == RASTER_CAP_ROUND,
		.hairline = st->line_width <= 1 && st->aa == RASTER_AA_NONE,
	};

	return pen;
}

static bool in_guard(const struct pen *pen, struct proto_point64 p)
{
	return p.x >= pen->guard[0] && p.y >= pen->guard[1] && p.x <= pen->guard[2] &&
	       p.y <= pen->guard[3];
}

/* An aliased hairline: its pixels in the clip's rows, a crossing per row at least. */
static void hairline_profile(struct profile *pf, const struct pen *pen, struct proto_point64 a,
			     struct proto_point64 b)
{
	double dx = fabs(b.x - a.x), dy = fabs(b.y - a.y);
	double per_row = min_d(dy >= 1 ? dx / dy : dx, (double)pf->clip.x1 - pf->clip.x0) + 1;

	add_rows(pf, min_d(a.y, b.y), max_d(a.y, b.y), per_row * COST_HAIR_PIXEL);
	pf->prep += COST_HAIR_LINE;
	if (!in_guard(pen, a) || !in_guard(pen, b))
		pf->prep += COST_FAR_CUT;
}

/*
 * What hairline_profile adds for a -> b in all, bounded without the clip's
 * rows and without a division: its rows not clipped (at most its height
 * and two), each at the pixels it would cost there, rounded up as add_rows
 * does. A row's pixels are min(dx / dy, clip_w) + 1 for dy >= 1, and
 * min(dx / dy, clip_w) (dy + 2) <= min(3 dx, clip_w (dy + 2)).
 */
static inline __attribute__((always_inline)) double
hairline_bound(const struct pen *pen, struct proto_point64 a, struct proto_point64 b,
	       double clip_w)
{
	double dx = fabs(b.x - a.x), dy = fabs(b.y - a.y), rows = dy + 2;
	double pixels = dy >= 1 ? min_d(3 * dx, clip_w * rows) : min_d(dx, clip_w) * rows;
	double far = in_guard(pen, a) && in_guard(pen, b) ? 0 : COST_FAR_CUT;

	return (pixels + rows) * COST_HAIR_PIXEL + rows + COST_HAIR_LINE + far;
}

/* hairlines_cheap's sum for points of encoding enc (a constant where inlined). */
static inline __attribute__((always_inline)) double
hairlines_sum(const struct proto_points *p, enum proto_coords enc, uint32_t n, bool seg,
	      bool closed, const struct pen *pen, double w)
{
	double sum = 0;

	for (uint32_t i = 1; i < n + closed && sum <= BAND_BUDGET; i += seg ? 2 : 1)
		sum += hairline_bound(pen, proto_points_get(p, enc, i - 1),
				      proto_points_get(p, enc, i == n ? 0 : i), w);
	return sum;
}

/*
 * hairline_bound of whole-pixel ends in integers, less its far term: every
 * term is an integer far below 2^53 (the clip's width is whole), so the
 * double sum is the same value.
 */
static inline __attribute__((always_inline)) uint64_t
hairline_bound16(struct proto_point16 a, struct proto_point16 b, int64_t clip_w)
{
	int32_t dx = b.x - a.x, dy = b.y - a.y;

	dx = dx < 0 ? -dx : dx;
	dy = dy < 0 ? -dy : dy;

	int64_t rows = dy + 2, cw = clip_w * rows, dx3 = 3 * (int64_t)dx;
	int64_t pixels = dy >= 1 ? (dx3 < cw ? dx3 : cw) : (dx < clip_w ? dx : clip_w) * rows;

	return (uint64_t)((pixels + rows) * COST_HAIR_PIXEL + rows + COST_HAIR_LINE);
}

/*
 * The sum of hairline_bound16 over lines no wider than the clip's width
 * whose |dx|, |dy| and level lines' |dx| sum to dx, dy and level: each is
 * (pixels + rows) COST_HAIR_PIXEL + rows + COST_HAIR_LINE with rows
 * |dy| + 2 and pixels 3 |dx| (|dx| <= w <= w rows / 3 when |dy| >= 1) or
 * 2 |dx| (level), so that the sum needs only those sums.
 */
static uint64_t narrow_sum(uint64_t lines, uint64_t dx, uint64_t dy, uint64_t level)
{
	return (3 * dx - level + dy + 2 * lines) * COST_HAIR_PIXEL + dy + 2 * lines +
	       lines * COST_HAIR_LINE;
}

/* a -> b's |dx|, |dy| and, level, |dx| added to s[0], s[1], s[2] */
static inline __attribute__((always_inline)) void
line_sums16(struct proto_point16 a, struct proto_point16 b, uint64_t s[3])
{
	int32_t dx = b.x - a.x, dy = b.y - a.y;

	dx = dx < 0 ? -dx : dx;
	dy = dy < 0 ? -dy : dy;
	s[0] += (uint64_t)dx;
	s[1] += (uint64_t)dy;
	s[2] += dy == 0 ? (uint64_t)dx : 0;
}

/* narrow_sum of a polyline of int16 points q (closed: the last to the first too). */
static uint64_t hairlines16_narrow(const struct proto_point16 *q, uint32_t n, bool closed)
{
	uint64_t s[3] = {0, 0, 0}, lines = (uint64_t)n - (n > 0) + closed;

	for (uint32_t i = 1; i < n; i++)
		line_sums16(q[i - 1], q[i], s);
	if (closed)
		line_sums16(q[n - 1], q[0], s);
	return narrow_sum(lines, s[0], s[1], s[2]);
}

/*
 * hairlines_sum of the int16 points of SEGMENTS or POLYLINE (lines from
 * each to the next, or pairs of them when seg): by narrow_sum when the
 * points' box lies in the guard and is no wider than the clip (SEGMENTS'
 * box and sums from the extent found in decoding), by hairline_bound16
 * when it lies in the guard, else with the far term of each line too.
 */
static uint64_t hairlines16_sum(const struct proto_request *req, bool closed,
				const struct pen *pen, int64_t w)
{
	bool seg = req->opcode == PROTO_SEGMENTS;
	const struct proto_segments16_extent *e = &req->u.segments.extent;
	const struct proto_point16 *q = (const struct proto_point16 *)(seg ? req->u.segments.pts
									   : req->u.polyline.pts);
	uint32_t n = seg ? 2 * req->u.segments.count : req->u.polyline.count;
	int32_t box[4];
	uint64_t sum = 0;
	bool guarded;

	if (seg)
		memcpy(box, e->box, sizeof(box));
	else
		proto_points16_box(q, n, box);
	guarded = box[0] >= pen->guard[0] && box[1] >= pen->guard[1] && box[2] <= pen->guard[2] &&
		  box[3] <= pen->guard[3];
	if (guarded && (int64_t)box[2] - box[0] <= w && seg)
		return narrow_sum(n / 2, (uint64_t)e->dx, (uint64_t)(e->sides - e->dx),
				  (uint64_t)e->level);
	if (guarded && (int64_t)box[2] - box[0] <= w)
		return hairlines16_narrow(q, n, closed);
	if (guarded) {
		for (uint32_t i = 1; seg && i < n && sum <= BAND_BUDGET; i += 2)
			sum += hairline_bound16(q[i - 1], q[i], w);
		for (uint32_t i = 1; !seg && i < n + closed && sum <= BAND_BUDGET; i++)
			sum += hairline_bound16(q[i - 1], q[i == n ? 0 : i], w);
		return sum;
	}
	for (uint32_t i = 1; i < n + closed && sum <= BAND_BUDGET; i += seg ? 2 : 1) {
		struct proto_point16 a = q[i - 1], b = q[i == n ? 0 : i];
		struct proto_point64 a64 = {a.x, a.y}, b64 = {b.x, b.y};

		sum += hairline_bound16(a, b, w) +
		       (in_guard(pen, a64) && in_guard(pen, b64) ? 0 : COST_FAR_CUT);
	}
	return sum;
}

/*
 * Whether the aliased hairlines of SEGMENTS or POLYLINE (no target) cost
 * at most BAND_BUDGET by hairline_bound: one pass over the points, no
 * rows, so that a batch of many short lines is drawn at once; a loop for
 * each encoding, in integers for int16.
 */
static bool hairlines_cheap(const struct proto_request *req, const struct pen *pen,
			    struct raster_rect clip)
{
	enum proto_coords enc = proto_request_coords(req);
	bool seg = req->opcode == PROTO_SEGMENTS;
	const struct proto_points *p = seg ? req->u.segments.pts : req->u.polyline.pts;
	uint32_t n = seg ? 2 * req->u.segments.count : req->u.polyline.count;
	bool closed = !seg && (req->flags & PROTO_POLYLINE_CLOSED) && n > 2;
	double w = (double)clip.x1 - clip.x0, sum;

	if (enc == PROTO_COORDS_I16)
		sum = (double)hairlines16_sum(req, closed, pen, (int64_t)clip.x1 - clip.x0);
	else if (enc == PROTO_COORDS_F64)
		sum = hairlines_sum(p, PROTO_COORDS_F64, n, seg, closed, pen, w);
	else
		sum = hairlines_sum(p, PROTO_COORDS_F32, n, seg, closed, pen, w);
	return sum <= BAND_BUDGET;
}

/*
 * A round join or cap at p turning by the angle whose cosine is dot (a cap:
 * -1): its points in the preparation, two edges over its disc's rows.
 */
static void arc_profile(struct profile *pf, const struct pen *pen, struct proto_point64 p,
			double dot)
{
	/* a join's share of a half turn's chords, and where it may cross the view's border its
	 * breaks */
	double turn = dot > -1 ? acos(min_d(dot, 1)) / M_PI : 1;
	bool inside = p.x - pen->hw >= pen->view[0] && p.y - pen->hw >= pen->view[1] &&
		      p.x + pen->hw <= pen->view[2] && p.y + pen->hw <= pen->view[3];
	double points =
		(inside ? 0 : ARC_FIXED_POINTS) + ceil((pen->cap_points - ARC_FIXED_POINTS) * turn);

	if (!in_guard(pen, p))
		return;
	pf->prep += (uint64_t)points * COST_ARC_POINT;
	pf->points += points;
	/* for a sampled fill's sort: its edges may all span the disc's rows (clamped to the border)
	 */
	if (pf->edge_row)
		add_count(pf, p.y - pen->hw, p.y + pen->hw, (uint64_t)points);
	add_rows(pf, p.y - pen->hw, p.y + pen->hw,
		 (2 + points / (2 * pen->hw + 1)) * max_d(pf->edge_row, COST_EDGE_ROW));
}

/*
 * A wide segment a -> b (a unit direction u): the four edges of its
 * rectangle, and the pixels it covers in each row it crosses (boxed,
 * unless one fill holds the whole stroke).
 */
static void segment_profile(struct profile *pf, const struct pen *pen, struct proto_point64 a,
			    struct proto_point64 b, bool own_fill)
{
	double dx = b.x - a.x, dy = b.y - a.y, len = hypot(dx, dy);
	double ux = len > 0 ? dx / len : 1, uy = len > 0 ? dy / len : 0, hw = pen->hw;
	double nx = -uy * hw, ny = ux * hw, span, y0, y1, rows;
	struct raster_point q[4] = {{a.x + nx, a.y + ny},
				    {b.x + nx, b.y + ny},
				    {b.x - nx, b.y - ny},
				    {a.x - nx, a.y - ny}};

	for (int i = 0; i < 4; i++)
		add_edge(pf, q[i], q[(i + 1) % 4]);
	pf->prep += 2 * COST_STROKE_POINT;
	pf->points += 4;
	if (!in_guard(pen, a) || !in_guard(pen, b))
		pf->prep += COST_FAR_CUT;
	if (!own_fill)
		return;
	pf->prep += COST_STROKE_CALL;
	span = min_d(fabs(dx) + 2 * hw, (double)pf->clip.x1 - pf->clip.x0);
	if (fabs(uy) > 1e-9)
		span = min_d(span, 2 * hw / fabs(uy) + fabs(ux / uy) + 1);
	y0 = min_d(a.y, b.y) - hw, y1 = max_d(a.y, b.y) + hw;
	rows = min_d(y1, pf->clip.y1) - max_d(y0, pf->clip.y0) + 1;
	add_target_box(pf, min_d(a.x, b.x) - hw, y0, max_d(a.x, b.x) + hw, y1, pf->target);
	/* a call spanning a quarter of the rows or more is made again in every band it meets */
	if (rows >= ((double)pf->clip.y1 - pf->clip.y0) / 4)
		pf->prep += COST_LONG_CALL;
	if (rows >= 1)
		add_rows(pf, y0, y1, (span + 2) * pf->pixel + call_cost(pf) / rows);
}

/* The cosine of the turn at b from a -> b to b -> c (1 when a side is empty). */
/* The cosine of the turn from direction u to v (1 when either is nothing). */
static double turn_dot(double ux, double uy, double vx, double vy)
{
	double n = hypot(ux, uy) * hypot(vx, vy);

	return n > 0 ? (ux * vx + uy * vy) / n : 1;
}

/* A polyline: one fill of its outline, a join at each inner point, caps when open. */
static void polyline_profile(struct profile *pf, const struct pen *pen,
			     const struct proto_request *req)
{
	const struct proto_points *pts = req->u.polyline.pts;
	enum proto_coords enc = proto_request_coords(req);
	uint32_t n = req->u.polyline.count;
	bool closed = (req->flags & PROTO_POLYLINE_CLOSED) && n > 2;
	double box[4] = NO_BOX, dx = 0, dy = 0, fx = 0, fy = 0;
	struct proto_point64 first = n ? proto_points_get(pts, enc, 0) : (struct proto_point64){0};
	struct proto_point64 a = first;

	/* as the stroker does, repeated points count once: a join is between distinct neighbours */
	for (uint32_t i = 1; i < n + closed; i++) {
		struct proto_point64 b = proto_points_get(pts, enc, i == n ? 0 : i);

		if (b.x == a.x && b.y == a.y)
			continue;
		grow_box(box, b);
		if (pen->hairline) {
			hairline_profile(pf, pen, a, b);
			a = b;
			continue;
		}
		segment_profile(pf, pen, a, b, false);
		if (pen->round_join && (dx || dy))
			arc_profile(pf, pen, a, turn_dot(dx, dy, b.x - a.x, b.y - a.y));
		if (!fx && !fy)
			fx = b.x - a.x, fy = b.y - a.y;
		dx = b.x - a.x, dy = b.y - a.y;
		a = b;
	}
	if (n)
		grow_box(box, first);
	if (pen->hairline && n)
		add_target_box(pf, box[0] - 1, box[1] - 1, box[2] + 1, box[3] + 1, pf->target);
	if (pen->hairline || n == 0)
		return;
	if (pen->round_join && closed)
		arc_profile(pf, pen, first, turn_dot(dx, dy, fx, fy));
	if (pen->round_cap && !closed) {
		arc_profile(pf, pen, first, -1);
		arc_profile(pf, pen, a, -1);
	}
	add_box(pf, box[0] - pen->hw, box[1] - pen->hw, box[2] + pen->hw, box[3] + pen->hw);
	call_end(pf);
}

/* Segments: each its own fill with two caps, or an aliased hairline. */
static void segments_profile(struct profile *pf, const struct pen *pen,
			     const struct proto_request *req)
{
	const struct proto_points *l = req->u.segments.pts;
	enum proto_coords enc = proto_request_coords(req);

	for (uint32_t i = 0; i < req->u.segments.count; i++) {
		struct proto_point64 a = proto_points_get(l, enc, 2 * (size_t)i);
		struct proto_point64 b = proto_points_get(l, enc, 2 * (size_t)i + 1);

		if (pen->hairline) {
			hairline_profile(pf, pen, a, b);
			add_target_box(pf, min_d(a.x, b.x) - 1, min_d(a.y, b.y) - 1,
				       max_d(a.x, b.x) + 1, max_d(a.y, b.y) + 1, pf->target);
			continue;
		}
		segment_profile(pf, pen, a, b, true);
		if (pen->round_cap) {
			arc_profile(pf, pen, a, -1);
			arc_profile(pf, pen, b, -1);
		}
		call_end(pf);
	}
}

/* The vertices of triangle i of a mesh request, in the order its topology gives. */
static void mesh_triangle(const struct proto_request *req, uint32_t i, struct proto_vertex64 t[3])
{
	uint8_t topo = req->u.mesh.m.topology;
	uint32_t k[3] = {3 * i, 3 * i + 1, 3 * i + 2};

	if (topo != PROTO_TOPO_LIST)
		k[0] = topo == PROTO_TOPO_FAN ? 0 : i, k[1] = i + 1, k[2] = i + 2;
	for (int j = 0; j < 3; j++)
		t[j] = proto_vertex_get(req, proto_index_get(req, k[j]));
}

/* Triangles of a mesh request. */
static uint32_t mesh_triangles(const struct proto_request *req)
{
	const struct proto_mesh *m = &req->u.mesh.m;
	uint32_t n = m->nindices ? m->nindices : m->nvertices;

	if (m->topology == PROTO_TOPO_LIST)
		return n / 3;
	return n >= 3 ? n - 2 : 0;
}

/*
 * Texels a pixel of the triangle t steps over along the texture's two
 * axes, the fewer of them: its uv's affine derivatives on screen, scaled
 * to the texture (perspective apart). Infinite for a triangle of no area.
 */
static double triangle_rho(const struct proto_vertex64 t[3], const struct raster_texture *tex)
{
	double ex1 = t[1].x - t[0].x, ey1 = t[1].y - t[0].y, ex2 = t[2].x - t[0].x;
	double ey2 = t[2].y - t[0].y, det = ex1 * ey2 - ey1 * ex2;
	double du1 = t[1].u - t[0].u, du2 = t[2].u - t[0].u, dv1 = t[1].v - t[0].v;
	double dv2 = t[2].v - t[0].v;
	double ru = max_d(fabs(du1 * ey2 - du2 * ey1), fabs(du2 * ex1 - du1 * ex2)) * tex->width;
	double rv = max_d(fabs(dv1 * ey2 - dv2 * ey1), fabs(dv2 * ex1 - dv1 * ex2)) * tex->height;

	return det != 0 ? min_d(ru, rv) / fabs(det) : INFINITY;
}

/* Whether a vertex of t has u or v outside 0 .. 1 (its samples take the wrap's path). */
static bool triangle_wraps(const struct proto_vertex64 t[3])
{
	for (int j = 0; j < 3; j++)
		if (!(t[j].u >= 0 && t[j].u <= 1 && t[j].v >= 0 && t[j].v <= 1))
			return true;
	return false;
}

/*
 * What the texture adds to each pixel a textured triangle t covers: its
 * sample (in the texture or past it), far taps, perspective.
 */
static double triangle_sample(const struct profile *pf, const struct proto_vertex64 t[3],
			      bool persp)
{
	const struct sample_cost *c = filter_cost(pf->smp);

	return (triangle_wraps(t) ? c->wrapped : c->mesh) +
	       far_cost(pf->smp, triangle_rho(t, pf->smp->texture)) + (persp ? c->persp : 0);
}

/* An edge of a mesh's triangles, its ends in order, and its edges a -> b less those b -> a. */
struct mesh_edge {
	uint64_t a[2], b[2]; /* the ends' coordinates' bits */
	struct raster_point pa, pb;
	int32_t count;
};

static uint64_t edge_hash(const uint64_t a[2], const uint64_t b[2])
{
	uint64_t h = a[0] * 0x9e3779b97f4a7c15u ^ a[1];

	h = (h ^ h >> 29) * 0xbf58476d1ce4e5b9u ^ b[0];
	h = (h ^ h >> 31) * 0x94d049bb133111ebu ^ b[1];
	return h ^ h >> 32;
}

static void point_bits(struct raster_point p, uint64_t v[2])
{
	memcpy(&v[0], &p.x, sizeof(v[0]));
	memcpy(&v[1], &p.y, sizeof(v[1]));
}

/* Whether the point of bits a comes before b (x, then y, as integers: any order will do). */
static bool bits_before(const uint64_t a[2], const uint64_t b[2])
{
	return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
}

/* Counts the edge p -> q of a counter-clockwise triangle in the table (slots of m + 1 ids). */
static void edge_count(struct mesh_edge *e, uint32_t *n, uint32_t *slot, uint32_t mask,
		       struct raster_point p, struct raster_point q)
{
	uint64_t a[2], b[2];
	int32_t dir = 1;
	uint32_t i;

	point_bits(p, a);
	point_bits(q, b);
	if (bits_before(b, a)) {
		uint64_t t[2] = {a[0], a[1]};
		struct raster_point r = p;

		a[0] = b[0], a[1] = b[1], b[0] = t[0], b[1] = t[1];
		p = q, q = r;
		dir = -1;
	}
	for (i = (uint32_t)edge_hash(a, b) & mask; slot[i]; i = (i + 1) & mask) {
		struct mesh_edge *x = &e[slot[i] - 1];

		if (!memcmp(x->a, a, sizeof(a)) && !memcmp(x->b, b, sizeof(b))) {
			x->count += dir;
			return;
		}
	}
	e[*n] = (struct mesh_edge){{a[0], a[1]}, {b[0], b[1]}, p, q, dir};
	slot[i] = ++*n;
}

/*
 * The outline an antialiased mesh's coverage mask is filled from
 * (raster/mesh_ring.c): its triangles' edges turned counter-clockwise,
 * less those that cancel (a -> b against b -> a between the same points),
 * each added as a fill's edge. Without the memory for the table every
 * edge is (a bound).
 */
static void mesh_outline(struct profile *pf, const struct proto_request *req, uint32_t n)
{
	uint32_t size = 16, used = 0;
	struct mesh_edge *e;
	uint32_t *slot;

	while (size < 6 * (uint64_t)n && size < (1u << 31))
		size *= 2;
	e = malloc(3 * (size_t)n * sizeof(*e) + 1);
	slot = calloc(size, sizeof(*slot));
	for (uint32_t i = 0; i < n; i++) {
		struct proto_vertex64 t[3];
		struct raster_point q[3];
		double area;

		mesh_triangle(req, i, t);
		for (int j = 0; j < 3; j++)
			q[j] = (struct raster_point){t[j].x, t[j].y};
		area = (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (q[1].y - q[0].y);
		if (area < 0) {
			struct raster_point r = q[1];

			q[1] = q[2], q[2] = r;
		}
		for (int j = 0; j < 3; j++) {
			if (e && slot && area != 0)
				edge_count(e, &used, slot, size - 1, q[j], q[(j + 1) % 3]);
			else
				add_edge(pf, q[j], q[(j + 1) % 3]);
		}
	}
	for (uint32_t i = 0; i < used; i++)
		for (int32_t k = e[i].count < 0 ? -e[i].count : e[i].count; k > 0; k--)
			add_edge(pf, e[i].pa, e[i].pb);
	free(slot);
	free(e);
}

/*
 * A mesh: each triangle's rows walked, and the pixels of its box in each
 * of them (owner, attributes, depth test); each pixel it covers shaded
 * (textured: sampled) and, antialiased, its coverage resolved under the AA
 * mode as an image's; the mesh's box blended once; antialiased, the
 * outline of its triangles filled as a fill's edges; the vertices
 * converted and the triangles binned again in every band. Untextured
 * pixels, and all of them where adaptive colour samples are refined, are
 * blended one by one; textured ones in runs, but for the pixels along
 * the outline (partial coverage).
 */
static void mesh_profile(struct profile *pf, const struct proto_request *req,
			 const struct raster_style *st)
{
	uint32_t n = mesh_triangles(req);
	bool persp = req->u.mesh.m.attrs & PROTO_VERTEX_W;
	bool alone = !pf->smp || (st->aa == RASTER_AA_ADAPTIVE &&
				  (req->u.mesh.m.attrs & PROTO_VERTEX_COLOR));
	bool aa = st->aa != RASTER_AA_NONE;
	double all[4] = NO_BOX;
	double mask = image_aa_cost(st->aa) - image_aa_cost(RASTER_AA_NONE);
	double covered = COST_MESH_SHADE + mask + (alone ? pf->op : pf->op_run);
	int32_t h = pf->clip.y1 - pf->clip.y0;
	int32_t *active = calloc((size_t)h + 1, sizeof(*active));
	uint64_t most = active ? 0 : n;

	for (uint32_t i = 0; i < n; i++) {
		struct proto_vertex64 t[3];
		struct raster_point q[3];
		double box[4] = NO_BOX, w;

		mesh_triangle(req, i, t);
		for (int j = 0; j < 3; j++) {
			q[j] = (struct raster_point){t[j].x, t[j].y};
			grow_box(box, (struct proto_point64){t[j].x, t[j].y});
		}
		w = min_d(box[2], pf->clip.x1) - max_d(box[0], pf->clip.x0);
		if (w >= 0) {
			double lo = max_d(floor(box[1]), pf->clip.y0);
			double hi = min_d(floor(box[3]), pf->clip.y1 - 1.0);

			add_rows(pf, box[1], box[3],
				 (w + 2) * COST_SHADE + COST_MESH_ROW +
					 pf->triangle / max_d(ceil(box[3]) - floor(box[1]), 1));
			add_convex(pf, q, 3, covered + (pf->smp ? triangle_sample(pf, t, persp) : 0));
			if (lo <= hi) {
				add_rows(pf, lo, lo, COST_MESH_SETUP);
				if (active) {
					active[(int32_t)lo - pf->clip.y0]++;
					active[(int32_t)hi - pf->clip.y0 + 1]--;
				}
			}
		}
		grow_box(all, (struct proto_point64){box[0], box[1]});
		grow_box(all, (struct proto_point64){box[2], box[3]});
	}
	if (n) {
		double w = min_d(all[2], pf->clip.x1) - max_d(all[0], pf->clip.x0);

		if (w >= 0)
			add_rows(pf, all[1], all[3], (w + 2) * COST_MESH_PIXEL);
		add_target_box(pf, all[0], all[1], all[2], all[3], COST_TARGET_COLOR);
	}
	for (int32_t i = 0, k = 0; active && i < h; i++) {
		k += active[i];
		most = (uint64_t)k > most ? (uint64_t)k : most;
	}
	free(active);
	pf->prep += most * COST_MESH_BAND;
	/* a mesh whose bands' set-up alone is over BAND_TURN_MAX is refused: no outline needed */
	if (aa && pf->prep <= BAND_TURN_MAX) {
		pf->edge_px = (st->aa == RASTER_AA_EXACT ? COST_OUTLINE_PIXEL : 0) +
			      (alone ? 0 : pf->op);
		mesh_outline(pf, req, n);
		pf->edge_px = 0;
	}
	pf->prep += (uint64_t)n * COST_TRIANGLE + (uint64_t)req->u.mesh.m.nvertices * COST_VERTEX;
	/* scratch: a triangle's setup as a point's, and the converted vertices (56 bytes each) */
	pf->points = (double)n + req->u.mesh.m.nvertices * 56.0 / BAND_BYTES_PER_POINT;
	call_end(pf);
}

/* Whether q is an axis-aligned rectangle with q0 q1 along x, as raster_draw_image asks. */
static bool axis_rect(const struct proto_point64 q[4])
{
	return q[0].y == q[1].y && q[1].x == q[2].x && q[2].y == q[3].y && q[3].x == q[0].x;
}

/*
 * Whether an IMAGE's quad maps the texture's texels 1:1 onto whole pixels:
 * an axis-aligned rectangle of the texture's size at whole coordinates.
 */
static bool image_one_to_one(const struct proto_request *req, const struct raster_texture *t)
{
	const struct proto_point64 *q = req->u.image.q;

	return axis_rect(q) && q[0].x == floor(q[0].x) && q[0].y == floor(q[0].y) &&
	       q[1].x - q[0].x == t->width && q[3].y - q[0].y == t->height;
}

/*
 * Texels a pixel of the quad q steps over along the texture's axes, the
 * more (*hi) and the fewer (*lo) of them: the texture's sides over the
 * shorter of the quad's sides that each maps to.
 */
static void quad_rho(const struct proto_point64 q[4], const struct raster_texture *t, double *lo,
		     double *hi)
{
	double u = min_d(hypot(q[1].x - q[0].x, q[1].y - q[0].y),
			 hypot(q[2].x - q[3].x, q[2].y - q[3].y));
	double v = min_d(hypot(q[3].x - q[0].x, q[3].y - q[0].y),
			 hypot(q[2].x - q[1].x, q[2].y - q[1].y));
	double ru = u > 0 ? t->width / u : INFINITY, rv = v > 0 ? t->height / v : INFINITY;

	*lo = min_d(ru, rv);
	*hi = max_d(ru, rv);
}

/*
 * Whether raster_draw_image draws q from tables of taps: an axis-aligned
 * rectangle, every pixel drawn wholly covered (aliased, or whole
 * coordinates), a filter that samples as nearest or bilinear there
 * (trilinear when magnified, rho at most 1; taken at 0.999 here, where
 * the rasterizer's rounding cannot decide otherwise).
 */
static bool image_scaled(const struct proto_point64 q[4], const struct raster_style *st,
			 const struct raster_sampler *smp, double rho)
{
	bool whole = true;

	for (int i = 0; i < 4; i++)
		whole = whole && q[i].x == floor(q[i].x) && q[i].y == floor(q[i].y);
	return axis_rect(q) && (st->aa == RASTER_AA_NONE || whole) &&
	       (smp->filter != RASTER_FILTER_TRILINEAR || !smp->texture->mipmaps || rho < 0.999);
}

/*
 * Whether the quad is a parallelogram up to rounding (2^-40 of its size),
 * which the rasterizer draws affine, without w.
 */
static bool parallelogram(const struct proto_point64 q[4])
{
	double dx = q[2].x - q[1].x - (q[3].x - q[0].x), dy = q[2].y - q[1].y - (q[3].y - q[0].y);
	double size = 0;

	for (int i = 1; i < 4; i++)
		size = max_d(size, max_d(fabs(q[i].x - q[0].x), fabs(q[i].y - q[0].y)));
	return max_d(fabs(dx), fabs(dy)) <= size * 0x1p-40;
}

/*
 * An image, by the rasterizer's path for it: texels 1:1 copied or blended
 * over its box's rows; an axis-aligned rectangle sampled from tables over
 * them; otherwise its quad's four edges as a fill's, and the pixels it
 * covers in each row sampled, shaded under the AA mode and blended. Its
 * quad set up again in every band.
 */
static void image_profile(struct profile *pf, const struct proto_request *req,
			  const struct raster_style *st, const struct raster_sampler *smp)
{
	const struct proto_point64 *q = req->u.image.q;
	const struct raster_texture *t = smp->texture;
	const struct sample_cost *c = filter_cost(smp);
	double box[4] = NO_BOX, w, lo, hi, pixel;
	struct raster_point p[4];

	for (int i = 0; i < 4; i++) {
		grow_box(box, q[i]);
		p[i] = rpt(q[i]);
	}
	quad_rho(q, t, &lo, &hi);
	add_target_box(pf, box[0], box[1], box[2], box[3], COST_TARGET_COLOR);
	pf->prep += COST_IMAGE;
	pf->points += 4;
	call_end(pf);
	if (image_one_to_one(req, t) || image_scaled(q, st, smp, hi)) {
		if (image_one_to_one(req, t))
			pixel = t->opaque && (st->blend == RASTER_BLEND_SRC_OVER ||
					      st->blend == RASTER_BLEND_SRC)
					? COST_COPY_PIXEL
					: COST_TEXEL_BLEND + pf->op_run;
		else
			pixel = (smp->filter == RASTER_FILTER_NEAREST ? COST_SCALED_NEAREST
								      : COST_SCALED_BILINEAR) +
				(far_texture(t) && hi > 1 ? COST_SCALED_FAR * min_d(hi / 16, 1) : 0) +
				pf->op_run;
		w = min_d(box[2], pf->clip.x1) - max_d(box[0], pf->clip.x0);
		if (w >= 0)
			add_rows(pf, box[1], box[3], (w + 2) * pixel);
		return;
	}
	pf->edge_px = st->aa == RASTER_AA_NONE	? 0
		      : st->aa == RASTER_AA_EXACT ? COST_OUTLINE_PIXEL + pf->op
						  : pf->op;
	for (int i = 0; i < 4; i++)
		add_edge(pf, p[i], p[(i + 1) % 4]);
	pf->edge_px = 0;
	pixel = image_aa_cost(st->aa) + pf->op_run + far_cost(smp, lo) +
		(far_texture(t) && (lo > 1 || hi >= FAR_LINE) ? c->far_near : 0) +
		(smp->filter == RASTER_FILTER_TRILINEAR && hi <= 1 ? COST_TRILINEAR_MAGNIFIED
								   : c->image);
	if (!parallelogram(q))
		pixel += c->persp;
	add_convex(pf, p, 4, pixel);
}

/*
 * A MOTION: the polygon once per time sample, posed at the instant the
 * rasterizer takes it (raster_motion_time: jittered and stochastic
 * instants lie anywhere in the shutter, not at the regular times) and
 * where it poses it (raster_motion_instant: from +1e308 to -1e308 is 0
 * half way there, not the overflow of their difference), its points
 * transformed, clipped and converted in every band, its edges and
 * box as a fill's (exact: the pixels where its edges meet, instant by
 * instant), its coverage summed over its own box grown by a pixel
 * (raster/motion.c); the swept box's pixels (the union of those boxes)
 * once more resolved and blended. A motion whose preparation alone is
 * over what a band may cost (256 samples of 65,536 points is 2.9e9) gets
 * no rows: no split bounds it, and band_cut refuses it at once.
 */
static void motion_profile(struct profile *pf, const struct proto_request *req)
{
	const struct proto_motion *m = &req->u.motion.m;
	const struct proto_runs *poly = &req->u.motion.poly;
	const struct raster_motion rm = {{m->pivot_x, m->pivot_y},
					 {m->from.tx, m->from.ty, m->from.angle, m->from.scale},
					 {m->to.tx, m->to.ty, m->to.angle, m->to.scale},
					 m->samples,
					 (enum raster_time)m->time,
					 m->seed};
	bool f64 = proto_request_f64(req);
	double all[4] = NO_BOX, w;
	bool read;

	pf->prep += (uint64_t)m->samples * poly->npoints * (COST_FILL_POINT + COST_MOTION_POINT);
	pf->points = poly->npoints;
	call_end(pf);
	if (pf->prep > BAND_TURN_MAX)
		return;
	pf->overlap = pf->edge_row == 0 && pf->edge_weight == 1;
	for (uint32_t k = 0; k < m->samples; k++) {
		struct raster_instant in = raster_motion_instant(&rm, raster_motion_time(&rm, k));
		double box[4] = NO_BOX;
		struct raster_point ring[PAIR_POINTS];

		/* one contour: the instant's pairs of edges in place of its wide pieces, as a fill's */
		pf->pairs = pf->overlap && poly->ncontours == 1 && pairs_fit(pf, poly->npoints);
		pf->paired_rows = pf->overlap && poly->ncontours == 1 && poly->npoints <= ENDS_POINTS;
		for (uint32_t i = 0, j = 0; i < poly->ncontours; j += poly->counts[i++]) {
			struct raster_point first = {0, 0}, prev = {0, 0};

			for (uint32_t e = 0; e < poly->counts[i]; e++) {
				struct proto_point64 p = proto_points_get(poly->pts, f64, j + e);
				struct raster_point q = raster_motion_move(&in, rm.pivot,
									   (struct raster_point){p.x, p.y});

				if (pf->pairs)
					ring[e] = q;
				if (e)
					add_edge(pf, prev, q);
				else
					first = q;
				prev = q;
				grow_box(box, (struct proto_point64){q.x, q.y});
			}
			if (poly->counts[i])
				add_edge(pf, prev, first);
		}
		if (pf->pairs)
			pair_ring(pf, ring, poly->npoints);
		pf->pairs = false;
		/* the sample drawn over its box, without the target, and summed over it grown */
		w = min_d(box[2], pf->clip.x1) - max_d(box[0], pf->clip.x0);
		if (w >= 0)
			add_rows(pf, box[1], box[3], (w + 2) * pf->pixel);
		w = min_d(box[2] + 1, pf->clip.x1) - max_d(box[0] - 1, pf->clip.x0);
		if (w >= 0)
			add_rows(pf, box[1] - 1, box[3] + 1, (w + 2) * COST_MOTION_PIXEL);
		if (pf->overlap)
			add_overlap(pf, max_d(min_d(box[2], pf->clip.x1) - max_d(box[0], pf->clip.x0), 1),
				    box[1], box[3]);
		grow_box(all, (struct proto_point64){box[0] - 1, box[1] - 1});
		grow_box(all, (struct proto_point64){box[2] + 1, box[3] + 1});
	}
	pf->overlap = false;
	w = min_d(all[2], pf->clip.x1) - max_d(all[0], pf->clip.x0);
	read = target_reads(pf, all,
			    (w + 2) * (min_d(all[3], pf->clip.y1) - max_d(all[1], pf->clip.y0) + 1));
	if (w >= 0)
		add_rows(pf, all[1], all[3], (w + 2) * (pf->pixel + pf->target + COST_MOTION_BLEND));
	if (read)
		add_target_runs(pf, all);
	target_call_end(pf, all);
}

/*
 * What the profile of a fill (fill: POLYGON, POLYGONS, MOTION) through
 * s's target reads, a target valid for s (raster_target_check); whether
 * its fill calls may write it: the stencil under an op that changes it,
 * the clip mask where a mask is written (it may be the same buffer).
 */
static void target_init(struct profile *pf, const struct raster_surface *s, bool fill)
{
	const struct raster_target *t = s->target;
	const struct raster_stencil_test *st = t ? t->stencil_test : NULL;

	pf->reads = t && fill && raster_target_check(t, s->width, s->height) == 0;
	if (!pf->reads)
		return;
	if (t->stencil) {
		pf->stencil = t->stencil->v;
		pf->stencil_stride = (size_t)t->stencil->stride;
		pf->writes = st->write_mask != 0 && (st->op_fail != RASTER_STENCIL_KEEP ||
						     st->op_pass != RASTER_STENCIL_KEEP);
	}
	if (t->clip_mask) {
		pf->clip_mask = t->clip_mask->a;
		pf->mask_stride = (size_t)t->clip_mask->stride;
		pf->writes = pf->writes || t->mask_out;
	}
	pf->read_most = TARGET_READ_MOST;
	pf->read_left = TARGET_READ_MAX * ((double)pf->clip.x1 - pf->clip.x0) *
			((double)pf->clip.y1 - pf->clip.y0);
}

/* Whether t's mask is zeroed outside each fill call's box: replaced or intersected. */
static bool mask_cleared(const struct raster_target *t)
{
	return t && t->mask_out &&
	       (t->mask_op == RASTER_MASK_REPLACE || t->mask_op == RASTER_MASK_INTERSECT);
}

/*
 * What req's fill calls through a target cost in every band beside their
 * boxes (a POLYGONS' polygons, empty ones too, each a call; any other
 * request one): each call's set-up (COST_TARGET_CALL), in the
 * preparation, and where the mask is cleared, its rows of the clip.
 */
static void target_calls(struct profile *pf, const struct proto_request *req)
{
	double calls = req->opcode == PROTO_POLYGONS ? req->u.polygon.ncontours : 1;
	double w = (double)pf->clip.x1 - pf->clip.x0, h = (double)pf->clip.y1 - pf->clip.y0;
	double px = w * h > BAND_MASK_NEAR ? BAND_MASK_PIXEL_FAR : BAND_MASK_PIXEL;

	pf->prep += (uint64_t)(calls * COST_TARGET_CALL);
	if (pf->clears)
		add_rows(pf, pf->clip.y0, pf->clip.y1 - 1, calls * (BAND_MASK_ROW + px * w));
}

/* The requests whose draws band_profile knows. */
static bool splittable(uint16_t opcode)
{
	return opcode == PROTO_POLYGON || opcode == PROTO_POLYGONS || opcode == PROTO_POLYLINE ||
	       opcode == PROTO_SEGMENTS || opcode == PROTO_MESH || opcode == PROTO_IMAGE ||
	       opcode == PROTO_MOTION;
}

bool band_profile(const struct proto_request *req, const struct raster_style *st,
		  const struct raster_sampler *smp, const struct raster_surface *s, uint64_t *rows,
		  uint64_t *prep, double *points)
{
	struct profile pf = {.clip = raster_surface_box(s), .d = rows};
	struct pen pen = pen_make(st, s);
	int32_t h = pf.clip.y1 - pf.clip.y0;
	bool polygon = req->opcode == PROTO_POLYGON || req->opcode == PROTO_POLYGONS ||
		       req->opcode == PROTO_MOTION;
	uint64_t sum = 0, count = 0, cols = 0, most = 0;

	if (!splittable(req->opcode) || (req->opcode == PROTO_IMAGE && !smp))
		return false;
	*prep = 0;
	*points = 0;
	if (h <= 0)
		return true;
	pf.edges = rows + h + 1;
	pf.cols = rows + 2 * (h + 1);
	pf.runs = rows + 3 * (h + 1);
	pf.edge_row = st->aa == RASTER_AA_EXACT ? 0
		      : polygon && st->aa == RASTER_AA_NONE && st->method != RASTER_METHOD_TESSELLATE
			  ? COST_POLYGON_EDGE_ROW_ALIASED
			  : edge_row_cost(st->aa);
	pf.edge_exact = polygon ? COST_POLYGON_EDGE_ROW : COST_EDGE_ROW;
	pf.pixel = (polygon && (st->aa == RASTER_AA_NONE || st->aa == RASTER_AA_EXACT)
			    ? COST_POLYGON_PIXEL
			    : pixel_cost(st->aa)) +
		   op_fill_cost(st->blend);
	pf.convex_pixel = (st->aa == RASTER_AA_NONE ? COST_CONVEX_PIXEL : COST_POLYGON_PIXEL) +
			  op_fill_cost(st->blend);
	/* through a target, the pixels covered are blended run by run */
	pf.target = pf.target_worst = s->target ? BAND_TARGET_PIXEL + op_cost(st->blend) : 0;
	pf.clears = mask_cleared(s->target);
	pf.target_one = BAND_TARGET_ONE + op_run_cost(st->blend);
	pf.target_run = BAND_TARGET_RUN + op_cost(st->blend) / 2 + op_run_cost(st->blend);
	pf.aliased = st->aa == RASTER_AA_NONE;
	pf.reorders = req->opcode == PROTO_POLYGON && pf.aliased &&
		      st->method != RASTER_METHOD_TESSELLATE;
	target_init(&pf, s, polygon);
	pf.edge_weight = st->method == RASTER_METHOD_TESSELLATE ? TESS_EDGES : 1;
	pf.convex_path = (st->aa == RASTER_AA_NONE || st->aa == RASTER_AA_EXACT) && !s->target &&
			 st->method != RASTER_METHOD_TESSELLATE;
	pf.sparse = pf.convex_path;
	pf.triangle = st->aa == RASTER_AA_NONE ? 0 : COST_TRIANGLE_AA;
	pf.smp = smp;
	pf.op = op_cost(st->blend);
	pf.op_run = op_run_cost(st->blend);
	for (int32_t i = 0; i < BAND_PROFILE_WORDS * (h + 1); i++)
		rows[i] = 0;
	if (pf.clip.x0 >= pf.clip.x1)
		return true;
	if (req->opcode == PROTO_POLYGON || req->opcode == PROTO_POLYGONS)
		fill_profile(&pf, req);
	else if (req->opcode == PROTO_POLYLINE)
		polyline_profile(&pf, &pen, req);
	else if (req->opcode == PROTO_MESH)
		mesh_profile(&pf, req, st);
	else if (req->opcode == PROTO_IMAGE)
		image_profile(&pf, req, st, smp);
	else if (req->opcode == PROTO_MOTION)
		motion_profile(&pf, req);
	else
		segments_profile(&pf, &pen, req);
	if (s->target)
		target_calls(&pf, req);
	for (int32_t i = 0; i < h; i++) {
		rows[i] = sum += rows[i];
		count += pf.edges[i];
		cols += pf.cols[i];
		most = count > most ? count : most;
		if (pf.overlap)
			rows[i] += overlap_row(count, cols, pf.overlap_w, pf.paired_rows);
		else if (pf.reorders)
			rows[i] += (uint64_t)reorder_row((double)count, (double)cols / PIECE_COLS,
							 pf.overlap_w);
	}
	/* a sampled fill sorts a band's first row's edges from scratch */
	if (st->aa != RASTER_AA_EXACT && st->aa != RASTER_AA_NONE)
		pf.prep += (uint64_t)(COST_SORT * (double)most * (double)most);
	*prep = pf.prep;
	*points = pf.call_points;
	return true;
}

/* The rows a band may draw beside its preparation: see band.h. */
static uint64_t band_target(uint64_t prep)
{
	uint64_t t = prep < BAND_BUDGET / 2 ? BAND_BUDGET - prep : prep;

	return t + prep > BAND_TURN_MAX ? BAND_TURN_MAX - prep : t;
}

/*
 * Where rows [a, e) of costs rows[] are cut in two stripes of about equal
 * cost (band.h), in rows from the clip's top: 0 when they are not worth
 * cutting beside their preparation prep.
 */
static uint16_t stripe_cut(const uint64_t *rows, int32_t a, int32_t e, uint64_t prep)
{
	uint64_t sum = 0, acc = 0;
	int32_t i = a;

	for (int32_t j = a; j < e; j++)
		sum += rows[j];
	if (e - a < 2 || sum < BAND_STRIPE_MIN || sum < BAND_STRIPE_PREP * prep)
		return 0;
	while (i < e - 1 && 2 * (acc + rows[i]) <= sum)
		acc += rows[i++];
	return (uint16_t)(i > a ? i : a + 1);
}

/* Each planned band's stripes (count 0: the draw's, also in b->stripe). */
static void cut_stripes(struct band *b, const uint64_t *rows, uint64_t prep)
{
	int32_t h = b->clip.y1 - b->clip.y0;

	b->cuts[0] = b->count ? 0 : stripe_cut(rows, 0, h, prep);
	for (uint32_t i = 0; i < b->count; i++)
		b->cuts[i] = stripe_cut(rows, i ? b->ends[i - 1] : 0, b->ends[i], prep);
	b->stripe = b->count || !b->cuts[0] ? 0 : b->clip.y0 + b->cuts[0];
}

/* No stripes for the draw planned. */
static void no_stripes(struct band *b)
{
	for (uint32_t i = 0; i < (b->count ? b->count : 1); i++)
		b->cuts[i] = 0;
	b->stripe = 0;
}

int band_cut(struct band *b, struct raster_rect clip, const uint64_t *rows, uint64_t prep,
	     const char **why)
{
	int32_t h = clip.y1 - clip.y0;
	uint64_t total = prep, most = 0, t = band_target(prep), acc = 0;

	b->clip = clip;
	b->count = b->next = 0;
	b->parts = 1;
	b->row = clip.y0;
	no_stripes(b);
	for (int32_t i = 0; i < h; i++) {
		total += rows[i];
		most = rows[i] > most ? rows[i] : most;
	}
	if (total <= BAND_BUDGET) {
		cut_stripes(b, rows, prep);
		return 0;
	}
	if (prep + most > BAND_TURN_MAX) {
		*why = WHY_ROW;
		return -E2BIG;
	}
	if (h < 2)
		return 0;
	for (int32_t i = 0; i < h; i++) {
		if (acc > 0 && acc + rows[i] > t) {
			if (b->count + 1 >= BAND_MAX_BANDS)
				break;
			b->ends[b->count++] = (uint16_t)i;
			acc = 0;
			total += prep;
		}
		acc += rows[i];
	}
	b->ends[b->count++] = (uint16_t)h;
	if (total > BAND_REQUEST_MAX || b->ends[b->count - 1] != h) {
		b->count = 0;
		*why = WHY_REQUEST;
		return -E2BIG;
	}
	cut_stripes(b, rows, prep);
	return 0;
}

/* The box of int16 points, in integers, grown into box. */
static void points_box16(const struct proto_point16 *q, size_t n, double box[4])
{
	int32_t b[4];

	proto_points16_box(q, n, b);
	if (!n)
		return;
	grow_box(box, (struct proto_point64){b[0], b[1]});
	grow_box(box, (struct proto_point64){b[2], b[3]});
}

/* The box of n points of encoding enc grown into box: a loop for each encoding. */
static void points_box(const struct proto_points *p, enum proto_coords enc, size_t n,
		       double box[4])
{
	if (enc == PROTO_COORDS_I16) {
		points_box16((const struct proto_point16 *)p, n, box);
		return;
	}
	for (size_t i = 0; enc == PROTO_COORDS_F64 && i < n; i++)
		grow_box(box, proto_points_get(p, PROTO_COORDS_F64, i));
	for (size_t i = 0; enc == PROTO_COORDS_F32 && i < n; i++)
		grow_box(box, proto_points_get(p, PROTO_COORDS_F32, i));
}

/*
 * Whether a draw the model skips as surely cheap may still be worth
 * stripes: its points' box covers BAND_STRIPE_AREA pixels of the clip
 * (segments and polylines grown by the stroke's reach). Few draws pass
 * (small objects in a batch do not), and those are profiled.
 */
static bool stripe_worth(const struct proto_request *req, const struct raster_style *st,
			 struct raster_rect clip)
{
	double box[4] = NO_BOX, pad = 1, w, h;
	const struct proto_points *p = NULL;
	size_t n = 0;

	if (req->opcode == PROTO_POLYGON || req->opcode == PROTO_POLYGONS)
		p = req->u.polygon.pts, n = req->u.polygon.npoints;
	else if (req->opcode == PROTO_POLYLINE)
		p = req->u.polyline.pts, n = req->u.polyline.count;
	else if (req->opcode == PROTO_SEGMENTS)
		p = req->u.segments.pts, n = 2 * (size_t)req->u.segments.count;
	if (req->opcode == PROTO_POLYLINE || req->opcode == PROTO_SEGMENTS)
		pad += raster_style_reach(st);
	points_box(p, proto_request_coords(req), n, box);
	if (req->opcode == PROTO_MESH) {
		for (uint32_t i = 0; i < req->u.mesh.m.nvertices; i++) {
			struct proto_vertex64 v = proto_vertex_get(req, i);

			grow_box(box, (struct proto_point64){v.x, v.y});
		}
	} else if (req->opcode == PROTO_IMAGE) {
		for (int i = 0; i < 4; i++)
			grow_box(box, req->u.image.q[i]);
	}
	w = min_d(box[2] + pad, clip.x1) - max_d(box[0] - pad, clip.x0);
	h = min_d(box[3] + pad, clip.y1) - max_d(box[1] - pad, clip.y0);
	return w > 0 && h > 0 && w * h >= BAND_STRIPE_AREA;
}

/*
 * At least what band_profile charges an exact fill's n edges in a box of
 * w columns (two more) and h rows for where they meet: every row holding
 * all of them, each across the box (overlap_cost), or each pair of them
 * (add_pair), and all of them ending in every row (overlap_ends).
 */
static double cheap_overlap(double n, double w, double h)
{
	double k = min_d(n, OVERLAP_SEGS), m = k + min_d(n, OVERLAP_LEFT);

	return h * n *
		       (COST_OVERLAP * w + COST_OVERLAP_STEP * m * m +
			w * max_d(COST_PAIR * n / 2, overlap_wide(n, 1))) +
	       (n > 2 ? h * overlap_ends(n, n, w) : 0);
}

/*
 * The same of a POLYGON or POLYGONS in clip: each fill call in its box
 * (clamped), none for a convex polygon inside the clip (polygon_convex).
 */
static double cheap_fill_overlap(const struct proto_request *req, struct raster_rect clip)
{
	const struct proto_points *p = req->u.polygon.pts;
	const uint32_t *counts = req->u.polygon.counts;
	enum proto_coords enc = proto_request_coords(req);
	bool each = req->opcode == PROTO_POLYGONS;
	uint32_t nc = req->u.polygon.ncontours;
	double sum = 0, box[4] = NO_BOX, n = 0;

	for (size_t i = 0, k = 0; i < nc; k += counts[i++]) {
		double w, h;

		for (uint32_t j = 0; j < counts[i]; j++)
			grow_box(box, proto_points_get(p, enc, k + j));
		n += counts[i];
		if (!each && i + 1 < nc)
			continue;
		w = min_d(box[2], clip.x1) - max_d(box[0], clip.x0);
		h = min_d(box[3], clip.y1) - max_d(box[1], clip.y0) + 1;
		if (w >= 0 && h >= 1 &&
		    !((each || nc == 1) && polygon_convex(p, enc, k, counts[i], box, clip)))
			sum += cheap_overlap(n, w + 2, h);
		n = 0;
		box[0] = box[1] = INFINITY, box[2] = box[3] = -INFINITY;
	}
	return sum;
}

/*
 * Whether a bound of the cost, found without a profile, is within the
 * budget: every edge over every row of the clip (an aliased POLYGON's
 * every row sorted again), every pixel of the clip
 * per fill call, every round join or cap a whole circle. Small requests
 * are drawn at once without profiling; so is a batch of aliased hairlines
 * of any size whose lines' bounds (hairline_bound, never below what the
 * profile would give them) sum to at most the budget.
 */
static bool surely_cheap(const struct proto_request *req, const struct raster_style *st,
			 const struct raster_sampler *smp, const struct raster_surface *s,
			 struct raster_rect clip)
{
	double w = (double)clip.x1 - clip.x0 + 2, h = (double)clip.y1 - clip.y0 + 1;
	double edge = max_d(edge_row_cost(st->aa), COST_EDGE_ROW) * h + COST_CELL * w;
	double n, fills = 1, per_point = COST_FILL_POINT;
	struct pen pen;

	if (req->opcode == PROTO_POLYGON || req->opcode == PROTO_POLYGONS) {
		n = req->u.polygon.npoints;
		fills = req->opcode == PROTO_POLYGONS ? req->u.polygon.ncontours : 1;
		if (st->method == RASTER_METHOD_TESSELLATE)
			return false;
	} else if (req->opcode == PROTO_MOTION) {
		n = (double)req->u.motion.poly.npoints * req->u.motion.m.samples;
		fills = req->u.motion.m.samples + 1.0;
		per_point = COST_FILL_POINT + COST_MOTION_POINT;
	} else if (req->opcode == PROTO_MESH) {
		double px = pixel_cost(st->aa) + COST_SHADE + op_cost(st->blend);

		n = mesh_triangles(req);
		edge = 3 * edge + w * h * (px + (smp ? mesh_sample_most(smp) : 0));
		per_point = COST_TRIANGLE + 3 * COST_VERTEX;
	} else if (req->opcode == PROTO_IMAGE) {
		const struct sample_cost *c = filter_cost(smp);
		double px = image_aa_cost(st->aa) + op_cost(st->blend) + c->image + c->persp;

		n = 1;
		edge = 4 * edge + w * h * (px + c->far_most);
		per_point = COST_IMAGE;
	} else {
		pen = pen_make(st, s);
		if (pen.hairline && !s->target)
			return hairlines_cheap(req, &pen, clip);
		n = req->opcode == PROTO_POLYLINE ? req->u.polyline.count
						  : 2.0 * req->u.segments.count;
		fills = req->opcode == PROTO_POLYLINE ? 1 : n;
		edge = 2 * edge +
		       (2 * pen.cap_points + 2) * max_d(edge_row_cost(st->aa), COST_EDGE_ROW);
		per_point =
			COST_STROKE_POINT + COST_STROKE_CALL + 2 * pen.cap_points * COST_ARC_POINT;
	}
	if (n > SURELY_CHEAP_POINTS)
		return false;

	/* an exact fill's pixels where its edges meet, as if every row held all its pieces */
	double steps = 0;

	if (st->aa == RASTER_AA_EXACT && req->opcode == PROTO_MOTION)
		steps = cheap_overlap(n, w, h);
	else if (st->aa == RASTER_AA_EXACT &&
		 (req->opcode == PROTO_POLYGON || req->opcode == PROTO_POLYGONS))
		steps = cheap_fill_overlap(req, clip);
	else if (st->aa == RASTER_AA_EXACT && req->opcode != PROTO_MESH && req->opcode != PROTO_IMAGE)
		steps = h * COST_OVERLAP_STEP * n * min_d(n, OVERLAP_SEGS) * min_d(n, OVERLAP_SEGS);
	else if (st->aa == RASTER_AA_NONE && req->opcode == PROTO_POLYGON)
		steps = h * (COST_SORT_MOVE * (SORTED_MOVES * n + SORTED_MOVES_ROW) +
			     COST_SORT_RADIX * n);

	/*
	 * a fill call's set-up (through a target, the mask it may zero over
	 * the clip costs less than the clip's pixels at BAND_TARGET_PIXEL)
	 */
	double call = s->target ? COST_FILL_COLUMN * w + COST_TARGET_CALL : COST_FILL_CALL;

	return n * (edge + per_point) + steps +
		       fills * (w * h * (pixel_cost(st->aa) + op_fill_cost(st->blend) +
					 (s->target ? BAND_TARGET_PIXEL + op_cost(st->blend) : 0)) +
				call) <=
	       BAND_BUDGET;
}

static int compare_d(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Entries of the sorted v[0, n) that are <= x (strict: < x). */
static size_t count_below(const double *v, size_t n, double x, bool strict)
{
	size_t lo = 0, hi = n;

	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;

		if (v[mid] < x || (!strict && v[mid] == x))
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo;
}

/*
 * Pairs of the edges of contours [c0, c1) of a polygon request (points
 * from k on, n of them) whose rows overlap, a bound on the crossings a
 * tessellation must find (a random polygon of 65,536 points has about
 * 10^9): from the edges' sorted tops and bottoms, O(n log n), 16 bytes a
 * point of scratch, -ENOMEM.
 */
static int edge_pairs(const struct proto_request *req, uint32_t c0, uint32_t c1, size_t k, size_t n,
		      double *pairs)
{
	const struct proto_points *p = req->u.polygon.pts;
	const uint32_t *counts = req->u.polygon.counts;
	enum proto_coords enc = proto_request_coords(req);
	double *lo = malloc(2 * (n ? n : 1) * sizeof(double)), *hi = lo + n, sum = 0;
	size_t e = 0;

	if (!lo)
		return -ENOMEM;
	for (uint32_t i = c0; i < c1; k += counts[i++]) {
		for (uint32_t j = 0; j < counts[i]; j++, e++) {
			double a = proto_points_get(p, enc, k + j).y;
			double b = proto_points_get(p, enc, k + (j + 1 == counts[i] ? 0 : j + 1)).y;

			lo[e] = min_d(a, b), hi[e] = max_d(a, b);
		}
	}
	qsort(lo, n, sizeof(double), compare_d);
	qsort(hi, n, sizeof(double), compare_d);
	/* the others starting at or above an edge's bottom, less those ended above its top */
	for (size_t i = 0; i < n; i++)
		sum += (double)count_below(lo, n, hi[i], false) -
		       (double)count_below(hi, n, lo[i], true) - 1;
	free(lo);
	*pairs = sum / 2;
	return 0;
}

/*
 * A tessellating fill's tessellations, made again in every band (one, or
 * one per polygon of POLYGONS): each n log n in its points and each pair
 * of its edges that may cross, at most what BAND_TESS_SCRATCH lets it do.
 * 0, -E2BIG (its scratch is over room) or -ENOMEM.
 */
static int tessellate_cost(const struct proto_request *req, size_t room, uint64_t *cost)
{
	const uint32_t *counts = req->u.polygon.counts;
	bool each = req->opcode == PROTO_POLYGONS;
	uint32_t nc = req->u.polygon.ncontours;
	double sum = 0;

	if (2.0 * req->u.polygon.npoints * sizeof(double) > room)
		return -E2BIG;
	for (uint32_t i = 0, k = 0; i < nc; k += counts[i++]) {
		uint32_t end = each ? i + 1 : nc;
		double n = 0, pairs;
		int err;

		for (uint32_t j = i; j < end; j++)
			n += counts[j];
		err = edge_pairs(req, i, end, k, (size_t)n, &pairs);
		if (err < 0)
			return err;
		sum += min_d(n * log2(n + 2) * COST_TESS_POINT + pairs * COST_TESS_PAIR,
			     (double)TESS_WORK_MAX);
		if (!each)
			break;
	}
	*cost = (uint64_t)min_d(sum, 0x1p62);
	return 0;
}

int band_plan(struct band *b, const struct proto_request *req, const struct raster_style *st,
	      const struct raster_sampler *smp, const struct raster_surface *s, size_t room,
	      const char **why)
{
	struct raster_rect clip = raster_surface_box(s);
	size_t bytes = BAND_PROFILE_WORDS * ((size_t)(clip.y1 - clip.y0) + 1) * sizeof(uint64_t);
	bool fill = req->opcode == PROTO_POLYGON || req->opcode == PROTO_POLYGONS, cheap;
	uint64_t *rows, prep, tess = 0;
	double points;
	int err;

	b->count = b->next = 0;
	b->stripe = 0;
	if (fill && st->method == RASTER_METHOD_TESSELLATE && !raster_rect_empty(clip)) {
		err = tessellate_cost(req, room, &tess);
		if (err == -E2BIG)
			*why = "draw over the per-client memory limit";
		if (err < 0)
			return err;
	}
	if (!splittable(req->opcode) || (req->opcode == PROTO_IMAGE && !smp) ||
	    raster_rect_empty(clip))
		return 0;
	cheap = surely_cheap(req, st, smp, s, clip);
	if (cheap && (s->target || !stripe_worth(req, st, clip) || bytes > room))
		return 0;
	if (bytes > room) {
		*why = "draw over the per-client memory limit";
		return -E2BIG;
	}
	rows = malloc(bytes);
	if (!rows)
		return cheap ? 0 : -ENOMEM;
	band_profile(req, st, smp, s, rows, &prep, &points);
	err = band_cut(b, clip, rows, prep + tess, why);
	free(rows);
	if (cheap) {
		/* drawn at once, as without the profile: only its stripes come of it */
		b->count = b->next = 0;
		err = 0;
	} else if (!err && points * BAND_BYTES_PER_POINT > (double)(room - bytes)) {
		*why = "draw over the per-client memory limit";
		err = -E2BIG;
	}
	if (err || s->target || (fill && st->method == RASTER_METHOD_TESSELLATE) ||
	    BAND_STRIPES * points * BAND_BYTES_PER_POINT > (double)(room - bytes))
		no_stripes(b);
	return err;
}

struct raster_rect band_next(struct band *b)
{
	struct raster_rect r = b->clip;
	int32_t start = b->clip.y0 + (b->next ? b->ends[b->next - 1] : 0);
	int32_t end = b->clip.y0 + b->ends[b->next];
	int32_t step = (end - start + (int32_t)b->parts - 1) / (int32_t)b->parts;

	r.y0 = b->row > start ? b->row : start;
	r.y1 = r.y0 + step < end ? r.y0 + step : end;
	b->row = r.y1;
	b->stripe = 0;
	if (b->cuts[b->next] && b->parts == 1)
		b->stripe = b->clip.y0 + b->cuts[b->next];
	else if (b->cuts[b->next] && r.y1 - r.y0 >= 2)
		b->stripe = r.y0 + (r.y1 - r.y0) / 2;
	if (r.y1 == end)
		b->next++;
	return r;
}

void band_took(struct band *b, uint64_t ns)
{
	if (ns > BAND_SPLIT_OVER && b->parts < BAND_MAX_PARTS)
		b->parts *= 2;
	else if (ns < BAND_SPLIT_UNDER && b->parts > 1)
		b->parts /= 2;
}
