/* SPDX-License-Identifier: MIT */
/*
 * The peer: cairo's image backend drawing the same scenes into the memory of
 * a struct raster_surface (premultiplied ARGB32 is cairo's native format),
 * one path and one fill or stroke per shape, as a client would.
 */
#ifndef BENCH_PEER_H
#define BENCH_PEER_H

#include <stdbool.h>
#include <cairo.h>

#include "raster.h"
#include "scene.h"

/* A cairo context drawing into s->pixels; NULL on failure. */
cairo_t *peer_create(struct raster_surface *s);
void peer_destroy(cairo_t *cr); /* NULL-safe */

/*
 * Every shape of sc in colour argb (0xAARRGGBB, not premultiplied) with
 * operator op, filled with the scene's rule or stroked 1 px wide with butt
 * caps; antialias false is CAIRO_ANTIALIAS_NONE, true cairo's default
 * antialiasing.
 */
void peer_draw_scene(cairo_t *cr, const struct scene *sc, uint32_t argb, bool antialias,
		     cairo_operator_t op);

/* The rectangle [x, x + w) x [y, y + h) filled in argb with op, antialiased. */
void peer_fill_rect(cairo_t *cr, double x, double y, double w, double h, uint32_t argb,
		    cairo_operator_t op);

/* Replace every pixel by argb (CAIRO_OPERATOR_SOURCE paint). */
void peer_clear(cairo_t *cr, uint32_t argb);

#endif
