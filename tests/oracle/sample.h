/* SPDX-License-Identifier: MIT */
/* Stratified point sampling of a polygon (internal to tests/oracle/). */
#ifndef ORACLE_SAMPLE_H
#define ORACLE_SAMPLE_H

#include <stdint.h>

#include "clip.h"
#include "oracle.h"

/*
 * Count, per pixel of a w x h window, how many of its n x n sample-cell
 * centres have a winding number that passes rule. poly must already be
 * clipped to a box strictly containing the window. counts (w * h entries)
 * is overwritten. 0 or -ENOMEM.
 */
int oracle_sample_counts(uint32_t *counts, int w, int h, const struct clip_poly *poly,
			 enum oracle_rule rule, int n);

#endif
