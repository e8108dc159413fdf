/* SPDX-License-Identifier: MIT */
/*
 * The scene parser tests' one line: parsed from a copy into cmd, a reason
 * in why. For a test file of its own (static state).
 */
#ifndef TESTS_SCENE_LINE_H
#define TESTS_SCENE_LINE_H

#include <errno.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "rasterctl/scene.h"

static char why[SCENE_WHY_MAX];
static struct scene_cmd cmd;

/* Parse a copy of text as one line; a command parsed is freed by the next call. */
static int parse(const char *text)
{
	char *line = strdup(text);
	int ret;

	scene_cmd_finish(&cmd);
	why[0] = '\0';
	ret = scene_parse_line(line, &cmd, why);
	free(line);
	return ret;
}

/* Refused with a reason that mentions word. */
static bool refused_because(const char *text, const char *word)
{
	return parse(text) == -EINVAL && strstr(why, word);
}

#endif
