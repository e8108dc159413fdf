/* SPDX-License-Identifier: MIT */
/*
 * Who may use the display, and the privilege drop after opening it.
 *
 * Two layers guard the socket: its file mode and group (set by the
 * listener, or by systemd's socket unit), and this allow-list, checked on
 * every accepted connection against the peer's SO_PEERCRED uid and gid
 * and its supplementary groups (SO_PEERGROUPS). Root is always allowed.
 * Without --allow-uid/--allow-gid the list is the group of the socket
 * file. A refused peer gets ERROR {request 0, PROTO_ERR_STATE, why} and
 * is closed.
 */
#ifndef ACCESS_H
#define ACCESS_H

#include <stdbool.h>
#include <stddef.h>
#include <sys/types.h>

#define ACCESS_MAX_IDS 16

struct access_list {
	uid_t uids[ACCESS_MAX_IDS];
	gid_t gids[ACCESS_MAX_IDS];
	size_t nuids, ngids;
};

/* Add a user or group, by name or number: 0, -EINVAL (unknown) or -ENOSPC. */
int access_allow_uid(struct access_list *a, const char *name);
int access_allow_gid(struct access_list *a, const char *name);

/*
 * With nothing allowed yet: allow the group of the socket file at path, or
 * with path NULL of the one listen_fd is bound to (a socket passed by
 * systemd; one of our own is bound under a temporary name, listener.c).
 */
void access_default(struct access_list *a, int listen_fd, const char *path);

/* Whether the peer of the connected socket fd is allowed; *uid is set to its uid. */
bool access_check(const struct access_list *a, int fd, uid_t *uid);

/*
 * Become user (name or number), with its groups, for good: 0 or -errno
 * (logged). Done once the display and the socket are open.
 */
int access_drop(const char *user);

#endif
