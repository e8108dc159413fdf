/* SPDX-License-Identifier: MIT */
/* The listening socket on a path: parent directory, stale sockets, mode and group. */
#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "listener.h"
#include "log.h"

static int make_address(const char *path, struct sockaddr_un *addr)
{
	memset(addr, 0, sizeof(*addr));
	addr->sun_family = AF_UNIX;
	if (strlen(path) >= sizeof(addr->sun_path))
		return -ENAMETOOLONG;
	strcpy(addr->sun_path, path);
	return 0;
}

static void make_parent(const char *path)
{
	char dir[sizeof(((struct sockaddr_un *)0)->sun_path)];
	char *slash;

	snprintf(dir, sizeof(dir), "%s", path);
	slash = strrchr(dir, '/');
	if (!slash || slash == dir)
		return;
	*slash = '\0';
	if (mkdir(dir, 0755) == 0)
		log_info("created %s", dir);
}

/* Remove path if it is a socket that nobody listens on. */
static int remove_stale(const char *path, const struct sockaddr_un *addr)
{
	struct stat st;
	int fd, ret = 0;

	if (lstat(path, &st) < 0)
		return 0;
	if (!S_ISSOCK(st.st_mode))
		return -EEXIST;
	fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
	if (fd < 0)
		return -errno;
	if (connect(fd, (const struct sockaddr *)addr, sizeof(*addr)) == 0)
		ret = -EADDRINUSE;
	else if (unlink(path) < 0)
		ret = -errno;
	close(fd);
	return ret;
}

/*
 * Bind fd at path with mode (through the umask, so the file is never more
 * open) and group. It is bound under a temporary name beside path, given
 * its group and made to listen, and only then linked to path: a client
 * that finds path finds it ready, with its mode and group, and an existing
 * path is never replaced (link fails). A path too long for a temporary
 * name beside it is bound directly.
 */
static int bind_listen(int fd, const char *path, const struct sockaddr_un *addr, mode_t mode,
		       gid_t group)
{
	struct sockaddr_un tmp;
	char name[sizeof(tmp.sun_path)];
	bool direct = snprintf(name, sizeof(name), "%s.%ld~", path, (long)getpid()) >=
		      (int)sizeof(name);
	mode_t old = umask(~mode & 0777);
	int ret;

	if (direct)
		tmp = *addr;
	else
		make_address(name, &tmp);
	if (!direct)
		unlink(name);
	ret = bind(fd, (const struct sockaddr *)&tmp, sizeof(tmp));
	umask(old);
	if (ret < 0)
		return -errno;
	if ((group != (gid_t)-1 && chown(tmp.sun_path, (uid_t)-1, group) < 0) ||
	    listen(fd, 16) < 0 || (!direct && link(name, path) < 0))
		ret = -errno;
	if (!direct || ret < 0)
		unlink(tmp.sun_path);
	return ret;
}

int listener_open(const char *path, mode_t mode, gid_t group)
{
	struct sockaddr_un addr;
	int fd, ret = make_address(path, &addr);

	if (ret == 0) {
		make_parent(path);
		ret = remove_stale(path, &addr);
	}
	if (ret < 0) {
		log_error("socket %s: %s", path,
			  ret == -EADDRINUSE ? "another daemon is listening there"
					     : strerror(-ret));
		return ret;
	}
	fd = socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
	if (fd < 0)
		return -errno;
	ret = bind_listen(fd, path, &addr, mode, group);
	if (ret < 0) {
		log_error("socket %s: %s", path, strerror(-ret));
		close(fd);
		return ret;
	}
	return fd;
}
