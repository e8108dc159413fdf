/* SPDX-License-Identifier: MIT */
#include "peer.h"

cairo_t *peer_create(struct raster_surface *s)
{
	cairo_surface_t *cs;
	cairo_t *cr;

	cs = cairo_image_surface_create_for_data((unsigned char *)s->pixels, CAIRO_FORMAT_ARGB32,
						 s->width, s->height, s->stride * 4);
	if (cairo_surface_status(cs) != CAIRO_STATUS_SUCCESS) {
		cairo_surface_destroy(cs);
		return NULL;
	}
	cr = cairo_create(cs);
	cairo_surface_destroy(cs);
	if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
		cairo_destroy(cr);
		return NULL;
	}
	return cr;
}

void peer_destroy(cairo_t *cr)
{
	if (cr)
		cairo_destroy(cr);
}

static void set_colour(cairo_t *cr, uint32_t argb)
{
	cairo_set_source_rgba(cr, (argb >> 16 & 255) / 255.0, (argb >> 8 & 255) / 255.0,
			      (argb & 255) / 255.0, (argb >> 24) / 255.0);
}

static void add_shape(cairo_t *cr, const struct scene *sc, uint32_t i)
{
	const struct raster_point *p = scene_points(sc, i);
	uint32_t n = scene_npoints(sc, i);

	cairo_move_to(cr, p[0].x, p[0].y);
	for (uint32_t j = 1; j < n; j++)
		cairo_line_to(cr, p[j].x, p[j].y);
	if (sc->id != SCENE_LINES)
		cairo_close_path(cr);
}

void peer_draw_scene(cairo_t *cr, const struct scene *sc, uint32_t argb, bool antialias,
		     cairo_operator_t op)
{
	bool lines = sc->id == SCENE_LINES;

	/* The caller may have written to the pixels since the last call. */
	cairo_surface_mark_dirty(cairo_get_target(cr));
	set_colour(cr, argb);
	cairo_set_operator(cr, op);
	cairo_set_antialias(cr, antialias ? CAIRO_ANTIALIAS_DEFAULT : CAIRO_ANTIALIAS_NONE);
	cairo_set_fill_rule(cr, sc->rule == RASTER_FILL_EVEN_ODD ? CAIRO_FILL_RULE_EVEN_ODD
								 : CAIRO_FILL_RULE_WINDING);
	cairo_set_line_width(cr, 1);
	cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
	for (uint32_t i = 0; i < sc->nshapes; i++) {
		add_shape(cr, sc, i);
		if (lines)
			cairo_stroke(cr);
		else
			cairo_fill(cr);
	}
	cairo_surface_flush(cairo_get_target(cr));
}

void peer_fill_rect(cairo_t *cr, double x, double y, double w, double h, uint32_t argb,
		    cairo_operator_t op)
{
	cairo_surface_mark_dirty(cairo_get_target(cr));
	set_colour(cr, argb);
	cairo_set_operator(cr, op);
	cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
	cairo_rectangle(cr, x, y, w, h);
	cairo_fill(cr);
	cairo_surface_flush(cairo_get_target(cr));
}

void peer_clear(cairo_t *cr, uint32_t argb)
{
	cairo_surface_mark_dirty(cairo_get_target(cr));
	set_colour(cr, argb);
	cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
	cairo_paint(cr);
	cairo_surface_flush(cairo_get_target(cr));
}
