/* SPDX-License-Identifier: MIT */
/*
 * The run of consecutive edges of one contour that reached a cell, as
 * fill_exact.c keeps it (its comment says why such a run leaves two
 * adjacent winding numbers at most in the pixel): an arc below 180
 * degrees or a graph x(y), and how an edge joins it. fill_dense.c tags
 * the cells it cannot vouch for by the same functions on the same edge
 * ids, so that both fills find the same cells complex.
 *
 * The edges live in each fill's own array of edges (a struct run_edge
 * member of each): struct run_edges finds edge id's (1 ..) member.
 */
#ifndef RASTER_FILL_RUN_H
#define RASTER_FILL_RUN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/*
 * A cell's lo holds TAG_COMPLEX and what its run is not (RUN_NOT_ARC,
 * RUN_NOT_GRAPH); its hi the run's turn, TURN_LEFT or TURN_RIGHT once it
 * turned. Edge ids stay below all of them.
 */
#define TAG_COMPLEX 0x80000000u
#define RUN_NOT_ARC 0x40000000u
#define RUN_NOT_GRAPH 0x20000000u
#define TURN_LEFT 0x80000000u
#define TURN_RIGHT 0x40000000u
#define RUN_ID (RUN_NOT_GRAPH - 1)
/* The most edges a run may skip to join an edge, to be filled in by their own arrival. */
#define RUN_GAP 4

/*
 * A ring of n points is tested for being simple (fill_exact.c's
 * ring_simple) only while n is at most SIMPLE_MAX_POINTS and n^2 at most
 * SIMPLE_COST times the length of its edges in px, so that the test costs
 * less than the cells it can save work on.
 */
#define SIMPLE_MAX_POINTS 128
#define SIMPLE_COST 16

/*
 * An edge as a run sees it: its id (1 .. in the rings' order), for a
 * contour's first or last edge the other one's id (else 0), its
 * contour's first id, its direction along the contour (any common
 * scale), and the step into it from the edge before it (run_step_into).
 */
struct run_edge {
	uint32_t id, wrap, ring;
	int32_t vx, vy;
	uint32_t into_flags, into_turn;
};

/* A fill's edges: edge id's run_edge at at + (id - 1) * stride. */
struct run_edges {
	const char *at;
	size_t stride;
};

static inline const struct run_edge *run_edge(struct run_edges ed, uint32_t id)
{
	return (const struct run_edge *)(const void *)(ed.at + (size_t)(id - 1) * ed.stride);
}

/* The id of the edge after edge id in its contour, and of the one before it. */
static inline uint32_t run_next(struct run_edges ed, uint32_t id)
{
	uint32_t wrap = run_edge(ed, id)->wrap;

	return wrap && wrap < id ? wrap : id + 1;
}

static inline uint32_t run_prev(struct run_edges ed, uint32_t id)
{
	uint32_t wrap = run_edge(ed, id)->wrap;

	return wrap > id ? wrap : id - 1;
}

/* The side a cross product of two directions turns to: TURN_LEFT, TURN_RIGHT or 0. */
static inline uint32_t turn_sign(int64_t cross)
{
	return cross > 0 ? TURN_LEFT : cross < 0 ? TURN_RIGHT : 0;
}

/* The cross product of the directions of edges a and b in their contour. */
static inline int64_t run_cross(const struct run_edge *a, const struct run_edge *b)
{
	return (int64_t)a->vx * b->vy - (int64_t)a->vy * b->vx;
}

/*
 * Notes in b what the step from edge a to the next one b does to a run
 * (run_step), once, when the edges are built: either edge horizontal or
 * the two running different ways in y ends a graph, a fold back (no
 * turn, the directions opposed) ends an arc, and the turn's side.
 */
static inline void run_step_into(const struct run_edge *a, struct run_edge *b)
{
	int64_t cross = run_cross(a, b);
	int64_t dot = (int64_t)a->vx * b->vx + (int64_t)a->vy * b->vy;

	b->into_flags = 0;
	if (!a->vy || !b->vy || (a->vy > 0) != (b->vy > 0))
		b->into_flags |= RUN_NOT_GRAPH;
	if (!cross && dot <= 0)
		b->into_flags |= RUN_NOT_ARC;
	b->into_turn = turn_sign(cross);
}

/*
 * Adds the step into edge b from the one before it (run_step_into) to a
 * run of flags (its RUN_NOT_ARC and RUN_NOT_GRAPH) and turn (0 while it
 * went straight on), the run then going from edge first to edge last:
 * whether it is still a convex arc below 180 degrees or a graph x(y).
 */
static inline bool run_step(const struct run_edge *b, const struct run_edge *first,
			    const struct run_edge *last, uint32_t *flags, uint32_t *turn)
{
	*flags |= b->into_flags & RUN_NOT_GRAPH;
	if (*flags & RUN_NOT_ARC)
		return !(*flags & RUN_NOT_GRAPH);
	if ((b->into_flags & RUN_NOT_ARC) || (b->into_turn && *turn && *turn != b->into_turn)) {
		*flags |= RUN_NOT_ARC;	/* folding back, or turning back */
	} else if (b->into_turn) {
		*turn = b->into_turn;
		if (turn_sign(run_cross(first, last)) != *turn)	/* its sine has the turns' sign */
			*flags |= RUN_NOT_ARC;
	}
	return !(*flags & RUN_NOT_ARC) || !(*flags & RUN_NOT_GRAPH);
}

/*
 * Edge e reaches a cell whose run is *lo .. *hi (tags included): whether e
 * lies in the run or joins it at an end, over at most RUN_GAP edges of the
 * contour that have not reached the cell (yet: edges come in order of
 * their tops, not of the contour), every step as run_step allows; the run
 * grown to take it.
 */
static inline bool run_join(struct run_edges ed, uint32_t *clo, uint32_t *chi,
			    const struct run_edge *e)
{
	uint32_t lo = *clo & RUN_ID, flags = *clo & ~RUN_ID;
	uint32_t hi = *chi & RUN_ID, turn = *chi & ~RUN_ID;

	/*
	 * Most often e is the edge right after hi or right before lo, outside
	 * the run: the one step the rest would take, past hi when both hold.
	 */
	if (e->id != lo && e->id == run_next(ed, hi)) {
		if (!run_step(e, run_edge(ed, lo), e, &flags, &turn))
			return false;
		*clo = lo | flags;
		*chi = e->id | turn;
		return true;
	}
	if (e->id != hi && e->id == run_prev(ed, lo)) {
		if (!run_step(run_edge(ed, lo), e, run_edge(ed, hi), &flags, &turn))
			return false;
		*clo = e->id | flags;
		*chi = hi | turn;
		return true;
	}

	uint32_t first = run_edge(ed, lo)->ring, len = run_edge(ed, first)->wrap - first + 1;
	uint32_t span = hi >= lo ? hi - lo : hi + len - lo, at;

	if (e->ring != first)
		return false;
	at = e->id >= lo ? e->id - lo : e->id + len - lo;
	if (at <= span)
		return true;
	if (at - span <= len - at) {	/* nearer past hi */
		if (at - span > RUN_GAP + 1)
			return false;
		for (uint32_t k = hi; k != e->id; k = run_next(ed, k)) {
			const struct run_edge *b = run_edge(ed, run_next(ed, k));

			if (!run_step(b, run_edge(ed, lo), b, &flags, &turn))
				return false;
		}
		hi = e->id;
	} else {
		if (len - at > RUN_GAP + 1)
			return false;
		for (uint32_t k = lo; k != e->id; k = run_prev(ed, k))
			if (!run_step(run_edge(ed, k), run_edge(ed, run_prev(ed, k)), run_edge(ed, hi),
				      &flags, &turn))
				return false;
		lo = e->id;
	}
	*clo = lo | flags;
	*chi = hi | turn;
	return true;
}

#endif
