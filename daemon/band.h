/* SPDX-License-Identifier: MIT */
/*
 * Long draws in bands of rows. The daemon is one thread, so a request that
 * would keep it busy for long (a huge random polygon, a wide stroke of
 * thousands of long crossing segments) is carried out over several loop
 * turns, one band of the clip's rows per turn, and the other clients are
 * served between bands. Band by band gives the pixels of all at once but
 * where the rasterizer's rounding of the points at which a clip cuts edges
 * decides: two 8-bit steps of coverage at most, and aliased pixels whose
 * centre lies within 1/256 px of an edge (tests/integration/
 * test_daemon_bands.c). The connection's later requests wait for the last
 * band, and bands are drawn every other loop turn.
 *
 * The cost model, in edge rows: for each edge of the geometry the rows of
 * the clip it crosses (a stroke has two sides per segment, each grown by
 * the half width, and a join or cap per point), which is what the scan
 * converter's work grows with; an aliased hairline costs its pixels, of
 * which BAND_HAIRLINE_PIXELS make an edge row. Plus, per band, preparing
 * the whole geometry again (clipping and sorting it, building a stroke's
 * outline): BAND_PREP_FILL or BAND_PREP_STROKE edge rows a point (both
 * measured on 65,536 random points), one for a hairline's. A request over BAND_EDGE_ROWS is split
 * into bands of about BAND_EDGE_ROWS each, as long as the preparation of
 * all bands costs no more than the drawing: the longest turn is then
 * bounded by a few BAND_EDGE_ROWS for fills and by the preparation of the
 * largest stroke the limits allow (see tests/hostile/README.md).
 */
#ifndef BAND_H
#define BAND_H

#include <stdbool.h>
#include <stdint.h>

#include "proto.h"
#include "raster.h"

#define BAND_EDGE_ROWS (1u << 17)
#define BAND_PREP_FILL 2
#define BAND_PREP_STROKE 4
#define BAND_HAIRLINE_PIXELS 8

struct band {
	struct raster_rect clip; /* the request's clip */
	int32_t next;		 /* first row of the next band */
	int32_t rows;		 /* rows per band; 0: no draw in progress */
	bool waited;		 /* the loop turn since the last band was the others' */
};

/*
 * Edge rows of drawing req with style st inside clip (0 for requests never
 * split), and in *prep those of preparing its geometry for one band.
 */
uint64_t band_cost(const struct proto_request *req, const struct raster_style *st,
		   struct raster_rect clip, uint64_t *prep);

/* Split the draw into bands when its costs call for it: true when it did. */
bool band_begin(struct band *b, struct raster_rect clip, uint64_t cost, uint64_t prep);

static inline bool band_active(const struct band *b)
{
	return b->rows > 0;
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

/* The clip of the next band, now counted as drawn; the last one ends the split. */
struct raster_rect band_next(struct band *b);

/* Stop the split (a band failed). */
static inline void band_end(struct band *b)
{
	b->rows = 0;
}

#endif
