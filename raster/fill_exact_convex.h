/* SPDX-License-Identifier: MIT */
/* Exact area coverage of one convex ring in closed form (fill_exact_convex.c). */
#ifndef RASTER_FILL_EXACT_CONVEX_H
#define RASTER_FILL_EXACT_CONVEX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ctx.h"
#include "fill.h"

/* The bytes of ctx->edges that fill_exact_convex needs for a ring of npts points. */
size_t fill_exact_convex_bytes(uint32_t npts);

/*
 * fill_exact of r, one convex ring (fill_exact.c's rings_convex), into
 * ctx->edges, which holds fill_exact_convex_bytes(r->npts): each pixel
 * gets the area of the ring inside it, computed in double from the ring
 * and the pixel alone. With p->frags set, the coverage goes to those
 * fragments in place of p's pixels or a8. False, nothing drawn, when the
 * ring's left and right sides do not make up two chains from its top to
 * its bottom.
 */
bool fill_exact_convex(struct raster_ctx *ctx, const struct rings *r, const struct paint *p);

#endif
