// SPDX-License-Identifier: MIT
/* The SO_PEERCRED allow-list and the drop to an unprivileged user. */
#include <errno.h>
#include <grp.h>
#include <pwd.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "access.h"
#include "log.h"

/* A decimal id (digits only: no sign, no space), or -1 when name is not one. */
static long parse_id(const char *name)
{
	char *end;
	long v;

	errno = 0;
	v = strtol(name, &end, 10);
	if (*name < '0' || *name > '9' || *end || errno || v > 0x7fffffffL)
		return -1;
	return v;
}

int access_allow_uid(struct access_list *a, const char *name)
{
	struct passwd *pw = getpwnam(name);
	long id = pw ? (long)pw->pw_uid : parse_id(name);

	if (id < 0)
		return -EINVAL;
	if (a->nuids == ACCESS_MAX_IDS)
		return -ENOSPC;
	a->uids[a->nuids++] = (uid_t)id;
	return 0;
}

int access_allow_gid(struct access_list *a, const char *name)
{
	struct group *gr = getgrnam(name);
	long id = gr ? (long)gr->gr_gid : parse_id(name);

	if (id < 0)
		return -EINVAL;
	if (a->ngids == ACCESS_MAX_IDS)
		return -ENOSPC;
	a->gids[a->ngids++] = (gid_t)id;
	return 0;
}

/* The group of the socket file listen_fd is bound to; our own when unknown. */
static gid_t socket_group(int listen_fd)
{
	struct sockaddr_un addr;
	socklen_t len = sizeof(addr);
	struct stat st;

	memset(&addr, 0, sizeof(addr));
	if (getsockname(listen_fd, (struct sockaddr *)&addr, &len) == 0 &&
	    addr.sun_family == AF_UNIX && addr.sun_path[0] && len <= sizeof(addr) &&
	    stat(addr.sun_path, &st) == 0)
		return st.st_gid;
	return getegid();
}

void access_default(struct access_list *a, int listen_fd)
{
	if (a->nuids || a->ngids)
		return;
	a->gids[a->ngids++] = socket_group(listen_fd);
	log_info("allowing root and group %u", (unsigned)a->gids[0]);
}

static bool has_gid(const struct access_list *a, gid_t gid)
{
	for (size_t i = 0; i < a->ngids; i++) {
		if (a->gids[i] == gid)
			return true;
	}
	return false;
}

/* Whether one of the peer's supplementary groups is allowed. */
static bool peer_groups_allowed(const struct access_list *a, int fd)
{
	gid_t groups[64];
	socklen_t len = sizeof(groups);

	if (getsockopt(fd, SOL_SOCKET, SO_PEERGROUPS, groups, &len) < 0)
		return false;
	for (size_t i = 0; i < len / sizeof(groups[0]); i++) {
		if (has_gid(a, groups[i]))
			return true;
	}
	return false;
}

bool access_check(const struct access_list *a, int fd, uid_t *uid)
{
	struct ucred cred;
	socklen_t len = sizeof(cred);

	*uid = (uid_t)-1;
	if (getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) < 0)
		return false;
	*uid = cred.uid;
	if (cred.uid == 0 || has_gid(a, cred.gid))
		return true;
	for (size_t i = 0; i < a->nuids; i++) {
		if (a->uids[i] == cred.uid)
			return true;
	}
	return peer_groups_allowed(a, fd);
}

int access_drop(const char *user)
{
	struct passwd *pw = getpwnam(user);
	long id = parse_id(user);

	if (!pw && id >= 0)
		pw = getpwuid((uid_t)id);
	if (!pw) {
		log_error("--user: no user named '%s'", user);
		return -EINVAL;
	}
	if (initgroups(pw->pw_name, pw->pw_gid) < 0 || setgid(pw->pw_gid) < 0 ||
	    setuid(pw->pw_uid) < 0) {
		int ret = -errno;

		log_error("cannot become user %s: %s", pw->pw_name, strerror(-ret));
		return ret;
	}
	/* A drop that can be undone is no drop. */
	if (pw->pw_uid != 0 && setuid(0) == 0) {
		log_error("still able to regain root after becoming %s", pw->pw_name);
		return -EPERM;
	}
	log_info("running as user %s (uid %u, gid %u)", pw->pw_name, (unsigned)pw->pw_uid,
		 (unsigned)pw->pw_gid);
	return 0;
}
