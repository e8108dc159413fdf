/* SPDX-License-Identifier: MIT */
/*
 * The rasterizer benchmark's parts. Each prints one line of key=value
 * fields per measurement on stdout, starting with the part's name; where a
 * target applies the line ends with target=... pass=yes|no.
 */
#ifndef BENCH_H
#define BENCH_H

#include <stdbool.h>
#include <stdio.h>

struct bench_opts {
	bool quick;	 /* a reduced set that runs in well under 30 s */
	unsigned reps;	 /* repetitions per timing, median reported */
	const char *csv; /* where the accuracy part writes its CSV, or NULL */
};

/* Error against run time of every AA mode on every scene ("accuracy" lines). */
int bench_accuracy(const struct bench_opts *o);

/*
 * The accuracy CSV (scene,mode,ms,rms,max,mismatch) at path, emptied when
 * fresh, else opened to add rows; its header written when it is empty.
 * NULL when path is NULL or on failure (errno set).
 */
FILE *accuracy_csv_open(const char *path, bool fresh);

/* Our rasterizer and cairo side by side at 1920x1080 ("bench" lines). */
int bench_compare(const struct bench_opts *o);

/* Time against vertex count and covered area, log-log slopes ("scaling" lines). */
int bench_scaling(const struct bench_opts *o);

/*
 * Growth exponent of the part of the time ms[i] that grows with x[i]: the
 * least-squares slope of log(ms - ms[0]) against log(x) over the points at
 * least 1.5 times the first one's time, where a call's fixed cost no longer
 * dominates; *from is the first of them. NaN when fewer than two are.
 */
double scaling_slope(const double *x, const double *ms, unsigned npoints, unsigned *from);

/* Tessellated against scanline fills, and time and triangles against vertex count ("tessellate" lines). */
int bench_tessellate(const struct bench_opts *o);

/* Gouraud meshes against cairo's mesh pattern, the depth test's cost, shading error ("mesh" lines). */
int bench_mesh(const struct bench_opts *o);

/* Images and textured meshes against cairo and memcpy, filters' error ("texture" lines). */
int bench_texture(const struct bench_opts *o);

/* Each blend operator against SRC_OVER and against cairo's same operator ("blend" lines). */
int bench_blend(const struct bench_opts *o);

/* Temporal antialiasing through the accumulation buffer: error and time against frames ("accuracy" lines). */
int bench_accum(const struct bench_opts *o);

/* Flood fills against wmemset of the same pixels and a per-pixel search ("bench flood" lines). */
int bench_flood(const struct bench_opts *o);

/* The daemon's cost model against image, textured mesh and texture work times ("cost" lines). */
int bench_cost(const struct bench_opts *o);

/* Motion blur's error against time by instants and placement, and the wagon wheel ("accuracy", "motion" lines). */
int bench_motion(const struct bench_opts *o);
/* Draws through a stencil test (and a clip mask) against the same draws without ("target" lines).
 */
int bench_target(const struct bench_opts *o);

/* The compare scenes and a full frame's composition by one and two worker threads ("threads" lines). */
int bench_threads(const struct bench_opts *o);

/* Text: rasterd's engine against cairo-ft, cached and uncached glyphs ("bench text-*", "text" lines). */
int bench_text(const struct bench_opts *o);

#endif
