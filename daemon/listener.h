/* SPDX-License-Identifier: MIT */
/* The daemon's listening Unix socket. */
#ifndef LISTENER_H
#define LISTENER_H

#include <sys/types.h>

/*
 * Bind and listen on path with the given mode and group ((gid_t)-1: keep).
 * Creates a missing parent directory (0755). A stale socket file nobody
 * listens on is replaced; a live one is an error (-EADDRINUSE). Returns the
 * non-blocking fd or -errno (logged).
 */
int listener_open(const char *path, mode_t mode, gid_t group);

#endif
