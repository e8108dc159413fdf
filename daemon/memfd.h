/* SPDX-License-Identifier: MIT */
/*
 * A client's memfd, passed with a request (TEXTURE_MEMFD, FONT_MEMFD):
 * checked before the daemon maps it. It must be one (a regular file on
 * tmpfs whose seals F_GET_SEALS reads), carry F_SEAL_SHRINK, and hold the
 * bytes the request names when it is checked: it can then never be
 * shorter, so no page of a mapping of them goes away under a read (no
 * SIGBUS).
 */
#ifndef MEMFD_H
#define MEMFD_H

#include <stdint.h>

/*
 * Whether fd is such a memfd at least end bytes long: 0 and its seals in
 * *seals, -EINVAL with *why (not a memfd, not sealed against shrinking),
 * or -ERANGE when it is shorter (the caller names what it lacks).
 */
int memfd_check(int fd, uint64_t end, int *seals, const char **why);

#endif
