/* SPDX-License-Identifier: MIT */
/* The antialiased 1-px hairline (line_aa.c), for the line dispatch. */
#ifndef RASTER_LINE_AA_H
#define RASTER_LINE_AA_H

#include "raster.h"

struct target_frags;

/*
 * Exact coverage of the 1 x length rectangle of a -> b (any other aa mode:
 * that mode's coverage of it). Input is already checked: a checked surface
 * and style, finite points. f set (the exact mode): the fill's fragments,
 * as polygon_fill_frags takes them (fill.h). 0, or what
 * polygon_fill_frags returns.
 */
int line_draw_aa(struct raster_ctx *ctx, struct raster_surface *s, struct raster_point a,
		 struct raster_point b, const struct raster_style *style,
		 const struct target_frags *f);

#endif
