/* SPDX-License-Identifier: MIT */
/*
 * systemd glue: socket activation and readiness notification. With
 * libsystemd, its sd_listen_fds() and sd_notify(); without it, the two small
 * documented protocols (sd_listen_fds(3), sd_notify(3)): LISTEN_PID names
 * this process and LISTEN_FDS counts fds from 3; NOTIFY_SOCKET is the path
 * of a datagram socket ('@' for the abstract namespace) that takes "STATE=...".
 */
#include <errno.h>
#include <fcntl.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "log.h"
#include "systemd.h"

#ifdef HAVE_LIBSYSTEMD
#include <systemd/sd-daemon.h>

int systemd_listen_fd(void)
{
	int n = sd_listen_fds(1);

	if (n < 0)
		return n;
	if (n == 0)
		return -ENOENT;
	if (n > 1)
		log_warn("socket activation passed %d fds; using the first", n);
	fcntl(SD_LISTEN_FDS_START, F_SETFL, O_NONBLOCK);
	return SD_LISTEN_FDS_START;
}

void systemd_notify(const char *state)
{
	sd_notify(0, state);
}

#else

#define LISTEN_FDS_START 3

int systemd_listen_fd(void)
{
	const char *pid = getenv("LISTEN_PID"), *fds = getenv("LISTEN_FDS");
	int n;

	if (!pid || !fds || strtol(pid, NULL, 10) != (long)getpid())
		return -ENOENT;
	n = (int)strtol(fds, NULL, 10);
	unsetenv("LISTEN_PID");
	unsetenv("LISTEN_FDS");
	unsetenv("LISTEN_FDNAMES");
	if (n < 1)
		return -ENOENT;
	if (n > 1)
		log_warn("socket activation passed %d fds; using the first", n);
	fcntl(LISTEN_FDS_START, F_SETFD, FD_CLOEXEC);
	fcntl(LISTEN_FDS_START, F_SETFL, O_NONBLOCK);
	return LISTEN_FDS_START;
}

void systemd_notify(const char *state)
{
	const char *path = getenv("NOTIFY_SOCKET");
	struct sockaddr_un addr = {.sun_family = AF_UNIX};
	size_t len;
	int fd;

	if (!path || (path[0] != '/' && path[0] != '@'))
		return;
	len = strlen(path);
	if (len >= sizeof(addr.sun_path))
		return;
	memcpy(addr.sun_path, path, len);
	if (path[0] == '@')
		addr.sun_path[0] = '\0';
	fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
	if (fd < 0)
		return;
	if (sendto(fd, state, strlen(state), MSG_NOSIGNAL, (struct sockaddr *)&addr,
		   (socklen_t)(offsetof(struct sockaddr_un, sun_path) + len)) < 0)
		log_warn("notifying the service manager: %s", strerror(errno));
	close(fd);
}

#endif
