// SPDX-License-Identifier: MIT
/*
 * Fuzz target: rasterctl's scene-file parser. The input is a scene file;
 * each line goes through scene_parse_line() as rasterctl reads it. A parsed
 * command must be one the protocol can carry: finite coordinates, counts
 * that add up and stay within the protocol's limits, the file of an image
 * or texture named, texture ids the scene may use, the stencil, mask,
 * accum, motion and flood values in range, a font's name and a text's
 * style as librasterd sends them (a rotation, a size within 4096 px, a
 * language tag); a refusal must say why.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "proto.h"
#include "rasterctl/scene.h"

static bool finite_pose(const struct rd_pose *p)
{
	return isfinite(p->tx) && isfinite(p->ty) && isfinite(p->angle) && isfinite(p->scale) &&
	       p->scale > 0;
}

/* The stencil, mask, accum, motion and flood values are in the protocol's ranges. */
static void check_buffers(const struct scene_cmd *cmd)
{
	const struct rd_motion *m = &cmd->u.motion;

	if (cmd->op == SCENE_STENCIL)
		FUZZ_ASSERT((unsigned)cmd->u.stencil.func <= RD_STENCIL_ALWAYS &&
			    (unsigned)cmd->u.stencil.op_fail <= RD_STENCIL_INVERT &&
			    (unsigned)cmd->u.stencil.op_pass <= RD_STENCIL_INVERT);
	if (cmd->op == SCENE_MASK)
		FUZZ_ASSERT((unsigned)cmd->u.mask.op <= RD_MASK_SUBTRACT);
	if (cmd->op == SCENE_ACCUM)
		FUZZ_ASSERT((unsigned)cmd->u.accum.op <= RD_ACCUM_RETURN &&
			    isfinite(cmd->u.accum.value));
	if (cmd->op == SCENE_MOTION)
		FUZZ_ASSERT(m->samples >= 1 && m->samples <= PROTO_MAX_TIME_SAMPLES &&
			    (unsigned)m->time <= RD_TIME_STOCHASTIC && isfinite(m->pivot.x) &&
			    isfinite(m->pivot.y) && finite_pose(&m->from) && finite_pose(&m->to) &&
			    cmd->npts > 0);
	if (cmd->op == SCENE_FLOOD)
		FUZZ_ASSERT((unsigned)cmd->u.flood.mode <= RD_FLOOD_BOUNDARY &&
			    (cmd->u.flood.connectivity == 4 || cmd->u.flood.connectivity == 8) &&
			    cmd->u.flood.tolerance <= 255);
	if (cmd->op == SCENE_FREE_BUFFERS)
		FUZZ_ASSERT(cmd->u.buffers && !(cmd->u.buffers & ~RD_BUFFER_ALL));
}

/* Fonts and text as rd_font_* and rd_text take them. */
static void check_text(const struct scene_cmd *cmd)
{
	const struct rd_text_style *s = &cmd->u.text.style;
	const double *m = s->m;
	size_t lang = strnlen(cmd->u.text.language, sizeof(cmd->u.text.language));

	if (cmd->op == SCENE_FONT || cmd->op == SCENE_TEXT || cmd->op == SCENE_MEASURE)
		FUZZ_ASSERT(cmd->text && strlen(cmd->text) == cmd->text_len);
	else
		FUZZ_ASSERT(!cmd->text && !cmd->text_len);
	if (cmd->op == SCENE_FONT || cmd->op == SCENE_FONT_CLOSE)
		FUZZ_ASSERT(cmd->u.font.id && cmd->u.font.id != SCENE_DEFAULT_FONT);
	if (cmd->op == SCENE_FONT)
		FUZZ_ASSERT(cmd->text_len && (cmd->u.font.kind == SCENE_FONT_DATA ||
					      cmd->text_len <= RD_MAX_FONT_NAME));
	if (cmd->op != SCENE_TEXT && cmd->op != SCENE_MEASURE)
		return;
	FUZZ_ASSERT(cmd->text_len <= RD_MAX_TEXT && isfinite(cmd->u.text.x) &&
		    isfinite(cmd->u.text.y) && s->size > 0 && s->size <= RD_MAX_TEXT_SIZE);
	/* a rotation: unit columns, orthogonal, so the size stays what it says */
	FUZZ_ASSERT(fabs(m[0] * m[0] + m[2] * m[2] - 1) < 1e-12 && m[0] == m[3] && m[1] == -m[2]);
	FUZZ_ASSERT(s->font != SCENE_DEFAULT_FONT && s->fallback != SCENE_DEFAULT_FONT &&
		    (unsigned)s->align <= RD_ALIGN_RIGHT &&
		    (unsigned)s->baseline <= RD_BASELINE_BOTTOM &&
		    (unsigned)s->direction <= RD_DIR_RTL && (unsigned)s->hinting <= RD_HINT_LIGHT &&
		    !s->language && lang < sizeof(cmd->u.text.language));
	for (size_t i = 0; i < lang; i++)
		FUZZ_ASSERT(isalnum((unsigned char)cmd->u.text.language[i]) ||
			    cmd->u.text.language[i] == '-');
}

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
	check_buffers(cmd);
	check_text(cmd);
	if (cmd->op != SCENE_POLYGON && cmd->op != SCENE_POLYGONS && cmd->op != SCENE_TESSELLATE &&
	    cmd->op != SCENE_MOTION)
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
