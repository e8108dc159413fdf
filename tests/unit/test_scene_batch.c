// SPDX-License-Identifier: MIT
/*
 * rasterctl's scene parser, the batch commands: segments (four numbers a
 * line, their ends as points) and polygons (as polygon's contours, each a
 * polygon of its own), and their mistakes rejected with a reason.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "rasterctl/scene.h"

/* Parse a copy of text as one line. */
static int parse(const char *text, struct scene_cmd *cmd, char *why)
{
	char *line = strdup(text);
	int ret = scene_parse_line(line, cmd, why);

	free(line);
	return ret;
}

static void test_segments(void)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	CHECK(parse("segments 0 0 10 10  5.5 -1 6 7e2\n", &cmd, why) == 1, "%s", why);
	CHECK(cmd.op == SCENE_SEGMENTS && cmd.npts == 4, "op %d, %u ends", cmd.op, cmd.npts);
	CHECK(cmd.pts[2].x == 5.5f && cmd.pts[2].y == -1 && cmd.pts[3].x == 6 &&
		      cmd.pts[3].y == 700,
	      "second segment");
	scene_cmd_finish(&cmd);
	CHECK(parse("segments 0 0 10", &cmd, why) == -EINVAL && *why, "three numbers");
	CHECK(parse("segments 0 0 1 1 2 2", &cmd, why) == -EINVAL && *why, "six numbers");
	CHECK(parse("segments", &cmd, why) == -EINVAL && *why, "none");
	CHECK(parse("segments 0 0 1 nan", &cmd, why) == -EINVAL && *why, "NaN");
}

static void test_polygons(void)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	CHECK(parse("polygons 0 0 4 0 0 4 | 9 9 12 9 12 12 9 12", &cmd, why) == 1, "%s", why);
	CHECK(cmd.op == SCENE_POLYGONS && cmd.ncontours == 2 && cmd.npts == 7,
	      "op %d, %u polygons, %u points", cmd.op, cmd.ncontours, cmd.npts);
	CHECK(cmd.counts[0] == 3 && cmd.counts[1] == 4, "counts %u %u", cmd.counts[0],
	      cmd.counts[1]);
	scene_cmd_finish(&cmd);
	CHECK(parse("polygons 0 0 1 | 2 2 3 3", &cmd, why) == -EINVAL && *why, "odd numbers");
	CHECK(parse("polygons 0 0 1 1 |", &cmd, why) == -EINVAL && *why, "empty last polygon");
}

int main(void)
{
	RUN(test_segments);
	RUN(test_polygons);
	return check_done();
}
