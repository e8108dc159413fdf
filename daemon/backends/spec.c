/* SPDX-License-Identifier: MIT */
/* The argument grammars of the backends, one ':'/',' word at a time. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "proto.h"
#include "raster.h"
#include "gud_wire.h"
#include "spec.h"

/*
 * Walk the argument text: words separated by ':' (positional) or ',' (options:
 * every word after the first ','), calling word() for each non-empty one with
 * option telling which. Stops at the first non-zero return and returns it;
 * -ENOMEM when the text cannot be copied.
 */
static int walk_words(const char *args, int (*word)(void *data, const char *word, bool option),
		      void *data)
{
	char *copy = strdup(args ? args : "");
	bool option = false;
	int ret = 0;

	if (!copy)
		return -ENOMEM;
	for (char *p = copy; ret == 0 && *p;) {
		size_t n = strcspn(p, ":,");
		char sep = p[n];

		p[n] = '\0';
		if (*p)
			ret = word(data, p, option);
		option = option || sep == ',';
		p += n + (sep ? 1 : 0);
	}
	free(copy);
	return ret;
}

static int replace(char **dst, const char *src)
{
	free(*dst);
	*dst = strdup(src);
	return *dst ? 0 : -ENOMEM;
}

/* Walk args with word(), then give *path its default when no word set it. */
static int parse(const char *args, int (*word)(void *data, const char *word, bool option),
		 void *data, char **path, const char *fallback)
{
	int ret = walk_words(args, word, data);

	if (ret == 0 && !*path)
		ret = replace(path, fallback);
	return ret;
}

static int mem_size(const char *s, struct mem_spec *m)
{
	unsigned w, h;
	char end;

	if (sscanf(s, "%ux%u%c", &w, &h, &end) != 2 || w < 1 || h < 1 || w > RASTER_MAX_DIM ||
	    h > RASTER_MAX_DIM)
		return -EINVAL;
	m->width = w;
	m->height = h;
	return 0;
}

static int mem_word(void *data, const char *word, bool option)
{
	struct mem_spec *m = data;

	if (option && strncmp(word, "file=", 5) == 0 && word[5])
		return replace(&m->path, word + 5);
	if (option && strcmp(word, "dither") == 0) {
		m->dither = true;
		return 0;
	}
	if (!option && proto_format_parse(word)) {
		m->format = proto_format_parse(word);
		return 0;
	}
	if (!option && mem_size(word, m) == 0)
		return 0;
	log_error("mem backend: bad argument '%s' (expected WxH with sides 1 to %d, a "
		  "format: " PROTO_FORMAT_LIST "; file=PATH or dither)",
		  word, RASTER_MAX_DIM);
	return -EINVAL;
}

int spec_parse_mem(const char *args, struct mem_spec *out)
{
	*out = (struct mem_spec){MEM_DEFAULT_WIDTH, MEM_DEFAULT_HEIGHT, PROTO_FORMAT_XRGB8888, NULL,
				 false};
	return parse(args, mem_word, out, &out->path, MEM_DEFAULT_FILE);
}

void spec_finish_mem(struct mem_spec *s)
{
	free(s->path);
	s->path = NULL;
}

static int drm_mode(const char *s, struct drm_spec *d)
{
	unsigned width, height, hz = 0;
	char end;
	int n = sscanf(s, "%ux%u@%u%c", &width, &height, &hz, &end);

	if (n == 2 && strchr(s, '@'))
		return -EINVAL;
	if ((n != 2 && n != 3) || !width || !height)
		return -EINVAL;
	d->width = width;
	d->height = height;
	d->hz = hz;
	return 0;
}

static int drm_word(void *data, const char *word, bool option)
{
	struct drm_spec *d = data;

	if (option && strcmp(word, "rgb565") == 0)
		d->format = PROTO_FORMAT_RGB565;
	else if (option && strcmp(word, "xrgb8888") == 0)
		d->format = PROTO_FORMAT_XRGB8888;
	else if (option && strcmp(word, "nodither") == 0)
		d->dither = false;
	else if (!option && word[0] == '/')
		return replace(&d->device, word);
	else if (!option && drm_mode(word, d) == 0)
		return 0;
	else if (!option)
		return replace(&d->connector, word);
	else {
		log_error(
			"drm backend: unknown option '%s' (expected rgb565, xrgb8888 or nodither)",
			word);
		return -EINVAL;
	}
	return 0;
}

int spec_parse_drm(const char *args, struct drm_spec *out)
{
	*out = (struct drm_spec){.dither = true};
	return parse(args, drm_word, out, &out->device, DRM_DEFAULT_DEVICE);
}

void spec_finish_drm(struct drm_spec *s)
{
	free(s->device);
	free(s->connector);
	s->device = s->connector = NULL;
}

static int fbdev_word(void *data, const char *word, bool option)
{
	struct fbdev_spec *f = data;

	if (option && strcmp(word, "nodither") == 0) {
		f->dither = false;
		return 0;
	}
	if (option && strcmp(word, "nopan") == 0) {
		f->nopan = true;
		return 0;
	}
	if (!option && word[0] == '/')
		return replace(&f->device, word);
	log_error("fbdev backend: bad argument '%s' (expected /dev/fbN, nopan or nodither)", word);
	return -EINVAL;
}

int spec_parse_fbdev(const char *args, struct fbdev_spec *out)
{
	*out = (struct fbdev_spec){.dither = true};
	return parse(args, fbdev_word, out, &out->device, FBDEV_DEFAULT_DEVICE);
}

void spec_finish_fbdev(struct fbdev_spec *s)
{
	free(s->device);
	s->device = NULL;
}

/* A hex id of 1 to 4 digits, not 0. */
static bool parse_id(const char *s, uint16_t *out)
{
	size_t n = strspn(s, "0123456789abcdefABCDEF");
	unsigned long v;

	if (n < 1 || n > 4 || s[n])
		return false;
	v = strtoul(s, NULL, 16);
	*out = (uint16_t)v;
	return v != 0;
}

/* BUS.ADDR in decimal: 1..255 and 1..127. */
static bool parse_bus_addr(const char *s, struct gud_spec *g)
{
	unsigned bus, addr;
	char end;

	if (strspn(s, "0123456789.") != strlen(s) || sscanf(s, "%u.%u%c", &bus, &addr, &end) != 2 ||
	    bus < 1 || bus > 255 || addr < 1 || addr > 127)
		return false;
	g->bus = (uint8_t)bus;
	g->addr = (uint8_t)addr;
	return true;
}

struct gud_words {
	struct gud_spec *spec;
	unsigned positional; /* how many positional words so far */
};

static int gud_positional(struct gud_words *w, const char *word)
{
	struct gud_spec *g = w->spec;
	unsigned n = w->positional++;

	if (n == 0 && strchr(word, '.'))
		return parse_bus_addr(word, g) ? 0 : -EINVAL;
	if (n == 0)
		return parse_id(word, &g->vid) ? 0 : -EINVAL;
	if (n == 1 && g->vid)
		return parse_id(word, &g->pid) ? 0 : -EINVAL;
	return -EINVAL;
}

static int gud_option(struct gud_spec *g, const char *word)
{
	unsigned w, h;
	char end;

	if (strcmp(word, "nolz4") == 0) {
		g->lz4 = false;
		return 0;
	}
	if (strncmp(word, "format=", 7) == 0) {
		g->format = gud_format_parse(word + 7);
		return g->format ? 0 : -EINVAL;
	}
	if (sscanf(word, "%ux%u%c", &w, &h, &end) == 2 && w >= 1 && h >= 1 && w <= RASTER_MAX_DIM &&
	    h <= RASTER_MAX_DIM && strspn(word, "0123456789x") == strlen(word)) {
		g->width = w;
		g->height = h;
		return 0;
	}
	return -EINVAL;
}

static int gud_word(void *data, const char *word, bool option)
{
	struct gud_words *w = data;
	int ret = option ? gud_option(w->spec, word) : gud_positional(w, word);

	if (ret)
		log_error("gud backend: bad argument '%s' (expected VID:PID in hex or BUS.ADDR, "
			  "then nolz4, format=NAME with NAME one of " GUD_FORMAT_NAMES
			  ", or WxH with sides 1 to %d)",
			  word, RASTER_MAX_DIM);
	return ret;
}

int spec_parse_gud(const char *args, struct gud_spec *out)
{
	struct gud_words w = {out, 0};
	int ret;

	*out = (struct gud_spec){.lz4 = true};
	ret = walk_words(args, gud_word, &w);
	if (ret == 0 && out->vid && !out->pid) {
		log_error("gud backend: VID %04x without a PID (expected VID:PID)", out->vid);
		ret = -EINVAL;
	}
	return ret;
}
