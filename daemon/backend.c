/* SPDX-License-Identifier: MIT */
/* The table of output backends built into this daemon, and what they share. */
#include <stdio.h>
#include <string.h>

#include "backend.h"
#include "backends/backends.h"
#include "convert.h"
#include "proto.h"

const struct backend_impl *const backend_table[] = {
	&backend_mem,
#ifdef HAVE_DRM
	&backend_drm,
#endif
#ifdef HAVE_FBDEV
	&backend_fbdev,
#endif
#ifdef HAVE_GUD
	&backend_gud,
#endif
	NULL,
};

const struct backend_impl *backend_find(const char *spec)
{
	size_t len = strcspn(spec, ":,");

	for (size_t i = 0; backend_table[i]; i++) {
		if (strlen(backend_table[i]->name) == len &&
		    strncmp(backend_table[i]->name, spec, len) == 0)
			return backend_table[i];
	}
	return NULL;
}

size_t backend_names(char *out, size_t cap)
{
	size_t len = 0;

	for (size_t i = 0; backend_table[i]; i++) {
		int n = snprintf(out + (len < cap ? len : cap), len < cap ? cap - len : 0, "%s%s",
				 i ? " " : "", backend_table[i]->name);

		len += n > 0 ? (size_t)n : 0;
	}
	return len;
}

const char *backend_args(const char *spec)
{
	const char *end = spec + strcspn(spec, ":,");

	if (*end == ':')
		return end + 1;
	return *end ? end : NULL;
}

uint64_t backend_upload(struct damage_ages *ages, unsigned i, const struct damage *damage,
			const uint32_t *frame, int32_t stride, const struct backend_target *t)
{
	struct damage todo;
	uint64_t pixels = 0;

	damage_ages_take(ages, i, damage, &todo);
	for (size_t k = 0; k < todo.n; k++) {
		convert_rect(t->format, t->pixels, t->stride, frame, stride, todo.r[k], t->dither);
		pixels += (uint64_t)raster_rect_area(todo.r[k]);
	}
	return pixels * proto_format_bpp(t->format);
}
