// SPDX-License-Identifier: MIT
/*
 * Fuzz target: rasterctl's scene-file parser. The input is a scene file;
 * each line goes through scene_parse_line() as rasterctl reads it. A parsed
 * command must be one the protocol can carry: finite coordinates, counts
 * that add up and stay within the protocol's limits, the file of an image
 * or texture named, texture ids the scene may use; a refusal must say why.
 */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "proto.h"
#include "rasterctl/scene.h"

static void check_cmd(const struct scene_cmd *cmd)
{
	uint64_t sum = 0;

	for (uint32_t i = 0; i < cmd->npts; i++)
		FUZZ_ASSERT(isfinite(cmd->pts[i].x) && isfinite(cmd->pts[i].y));
	FUZZ_ASSERT(cmd->npts <= PROTO_MAX_POINTS);
	if (cmd->op == SCENE_POLYLINE)
		FUZZ_ASSERT(cmd->pts || cmd->npts == 0);
	for (uint32_t i = 0; i < cmd->nvertices; i++)
		FUZZ_ASSERT(isfinite(cmd->vertices[i].x) && isfinite(cmd->vertices[i].y) &&
			    isfinite(cmd->vertices[i].z) && cmd->vertices[i].w == 1 &&
			    isfinite(cmd->vertices[i].u) && isfinite(cmd->vertices[i].v));
	if (cmd->op == SCENE_IMAGE)
		FUZZ_ASSERT(isfinite(cmd->u.image.x) && isfinite(cmd->u.image.y) &&
			    isfinite(cmd->u.image.w) && isfinite(cmd->u.image.h) &&
			    (cmd->u.image.sized ? cmd->u.image.w > 0 && cmd->u.image.h > 0
						: cmd->u.image.w == 0 && cmd->u.image.h == 0) &&
			    (unsigned)cmd->u.image.filter <= RD_FILTER_TRILINEAR);
	if (cmd->op == SCENE_IMAGE || cmd->op == SCENE_TEXTURE)
		FUZZ_ASSERT(cmd->file && cmd->file[0]);
	else
		FUZZ_ASSERT(!cmd->file);
	if (cmd->op == SCENE_TEXTURE || cmd->op == SCENE_TEXTURE_FREE)
		FUZZ_ASSERT(cmd->u.texture.id && cmd->u.texture.id != SCENE_IMAGE_TEXTURE);
	if (cmd->op == SCENE_TEXTURE_USE)
		FUZZ_ASSERT(cmd->u.texture.id != SCENE_IMAGE_TEXTURE &&
			    (unsigned)cmd->u.texture.wrap_v <= RD_WRAP_MIRROR);
	for (uint32_t i = 0; i < cmd->nindices; i++)
		FUZZ_ASSERT(cmd->indices[i] < cmd->nvertices);
	if (cmd->op == SCENE_MESH && cmd->u.mesh.topology == RD_TRIANGLES)
		FUZZ_ASSERT((cmd->nindices ? cmd->nindices : cmd->nvertices) % 3 == 0);
	if (cmd->op != SCENE_POLYGON && cmd->op != SCENE_POLYGONS && cmd->op != SCENE_TESSELLATE)
		return;
	FUZZ_ASSERT(cmd->ncontours <= PROTO_MAX_CONTOURS);
	for (uint32_t i = 0; i < cmd->ncontours; i++)
		sum += cmd->counts[i];
	FUZZ_ASSERT(sum == cmd->npts);
}

static void parse_line(char *line)
{
	struct scene_cmd cmd;
	char why[SCENE_WHY_MAX];
	int ret;

	memset(why, 0, sizeof(why));
	ret = scene_parse_line(line, &cmd, why);
	FUZZ_ASSERT(ret == 1 || ret == 0 || ret == -EINVAL || ret == -ENOMEM);
	if (ret == -EINVAL)
		FUZZ_ASSERT(why[0] && memchr(why, '\0', sizeof(why)));
	if (ret != 1)
		return;
	check_cmd(&cmd);
	scene_cmd_finish(&cmd);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	size_t pos = 0;

	while (pos < size) {
		const uint8_t *nl = memchr(data + pos, '\n', size - pos);
		size_t len = nl ? (size_t)(nl - (data + pos)) : size - pos;
		/* Each line in a buffer of its own size, as rasterctl's getline gives it. */
		char *line = malloc(len + 1);

		if (!line)
			return 0;
		memcpy(line, data + pos, len);
		line[len] = '\0';
		parse_line(line);
		free(line);
		pos += len + 1;
	}
	return 0;
}
