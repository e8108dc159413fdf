/* SPDX-License-Identifier: MIT */
#include "raster.h"

struct raster_style raster_style_default(void)
{
	return (struct raster_style){
		.color = 0xffffffffu,
		.aa = RASTER_AA_EXACT,
		.rule = RASTER_FILL_NONZERO,
		.line_width = 0.0,
		.cap = RASTER_CAP_BUTT,
		.join = RASTER_JOIN_MITER,
		.miter_limit = 4.0,
		.seed = 0,
	};
}
