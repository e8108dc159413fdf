/* SPDX-License-Identifier: MIT */
/* The table of output backends built into this daemon. */
#include <string.h>

#include "backend.h"
#include "backends/backends.h"

const struct backend_impl *const backend_table[] = {
	&backend_mem,
#ifdef HAVE_DRM
	&backend_drm,
#endif
#ifdef HAVE_FBDEV
	&backend_fbdev,
#endif
	NULL,
};

const struct backend_impl *backend_find(const char *spec)
{
	size_t len = strcspn(spec, ":");

	for (size_t i = 0; backend_table[i]; i++) {
		if (strlen(backend_table[i]->name) == len &&
		    strncmp(backend_table[i]->name, spec, len) == 0)
			return backend_table[i];
	}
	return NULL;
}
