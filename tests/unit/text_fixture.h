/* SPDX-License-Identifier: MIT */
/*
 * What the text tests share: an engine, and fonts found by fontconfig
 * (text_font_match) and read into memory that the font releases.
 */
#ifndef TESTS_TEXT_FIXTURE_H
#define TESTS_TEXT_FIXTURE_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "text.h"

/* The bytes of the file at path, malloc'd; NULL when it cannot be read. */
static inline uint8_t *fixture_read(const char *path, size_t *len)
{
	FILE *f = fopen(path, "rb");
	uint8_t *b = NULL;
	long n;

	if (!f)
		return NULL;
	if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) > 0 && fseek(f, 0, SEEK_SET) == 0 &&
	    (b = malloc((size_t)n)) && fread(b, 1, (size_t)n, f) != (size_t)n) {
		free(b);
		b = NULL;
	}
	*len = b ? (size_t)n : 0;
	fclose(f);
	return b;
}

/*
 * The font fontconfig gives for pattern, opened in e, or NULL (and a line
 * saying why). *path, when not NULL, gets its file (malloc'd).
 */
static inline struct text_font *fixture_font(struct text_engine *e, const char *pattern,
					     char **path)
{
	const char *why = NULL;
	char *file = NULL;
	uint32_t index;
	size_t len;
	uint8_t *bytes;
	struct text_font *f;
	int err = text_font_match(e, pattern, &file, &index, &why);

	if (err) {
		printf("# no font for %s: %d %s\n", pattern, err, why ? why : "");
		return NULL;
	}
	bytes = fixture_read(file, &len);
	f = bytes ? text_font_open(e, bytes, len, index, free, bytes, &err, &why) : NULL;
	if (!f) {
		printf("# %s (%s) does not open: %d %s\n", pattern, file, err, why ? why : "");
		free(bytes);
	}
	if (path && f)
		*path = file;
	else
		free(file);
	return f;
}

#endif
