/* SPDX-License-Identifier: MIT */
/* The backend implementations, one per file in this folder, listed in backend.c. */
#ifndef BACKENDS_H
#define BACKENDS_H

#include "backend.h"

extern const struct backend_impl backend_mem;
extern const struct backend_impl backend_drm;
extern const struct backend_impl backend_fbdev;
extern const struct backend_impl backend_gud;

#endif
