// SPDX-License-Identifier: MIT
/* The rectangle a straight segment of a line or a stroke covers. */
#include <math.h>

#include "oracle.h"

void oracle_segment_rect(struct oracle_pt out[4], struct oracle_pt p, struct oracle_pt q,
			 double hw)
{
	double dx = q.x - p.x, dy = q.y - p.y, l = hypot(dx, dy);
	double nx = -dy / l * hw, ny = dx / l * hw;

	/* p - n, q - n, q + n, p + n: dx ny - dy nx = l hw > 0, a positive area */
	out[0] = (struct oracle_pt){p.x - nx, p.y - ny};
	out[1] = (struct oracle_pt){q.x - nx, q.y - ny};
	out[2] = (struct oracle_pt){q.x + nx, q.y + ny};
	out[3] = (struct oracle_pt){p.x + nx, p.y + ny};
}
