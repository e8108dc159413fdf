// SPDX-License-Identifier: MIT
/*
 * The daemon's allow-list (daemon/access.c): --allow-uid and --allow-gid
 * take numbers as they are and names through the user and group databases,
 * refuse unknown names and bad numbers with -EINVAL and a full list with
 * -ENOSPC; without either the socket file's group is allowed; and
 * access_check lets a peer in by its SO_PEERCRED uid, gid or supplementary
 * groups, root always, anyone else not. As root the peer is a child that
 * has become another user; otherwise it is this process.
 */
#include <errno.h>
#include <grp.h>
#include <pwd.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../check.h"
#include "access.h"
#include "log.h"

/* Who the peer of a socket from peer_socket() is, when this runs as root. */
#define PEER_UID 65532
#define PEER_GID 65533
#define PEER_GROUP 54321 /* its one supplementary group */

struct peer {
	int fd; /* our end; its peer has the credentials below */
	uid_t uid;
	gid_t gid;
	gid_t group; /* a supplementary group that is not gid, or (gid_t)-1 */
};

static void numbers_are_taken_as_they_are(void)
{
	struct access_list a = {0};

	CHECK(access_allow_uid(&a, "4242") == 0 && a.nuids == 1 && a.uids[0] == 4242, "uid 4242");
	CHECK(access_allow_gid(&a, "4343") == 0 && a.ngids == 1 && a.gids[0] == 4343, "gid 4343");
	CHECK(access_allow_uid(&a, "2147483647") == 0 && a.nuids == 2 && a.uids[1] == 2147483647u,
	      "the largest id");
}

static void names_are_looked_up(void)
{
	struct passwd *pw = getpwuid(getuid());
	struct group *gr = getgrgid(getgid());
	struct access_list a = {0};
	char user[256], group[256];

	CHECK(pw && gr, "this process's user and group have names");
	if (!pw || !gr)
		return;
	snprintf(user, sizeof(user), "%s", pw->pw_name);
	snprintf(group, sizeof(group), "%s", gr->gr_name);
	CHECK(access_allow_uid(&a, user) == 0 && a.nuids == 1 && a.uids[0] == getuid(), "user %s",
	      user);
	CHECK(access_allow_gid(&a, group) == 0 && a.ngids == 1 && a.gids[0] == getgid(), "group %s",
	      group);
	CHECK(access_allow_uid(&a, "root") == 0 && a.nuids == 2 && a.uids[1] == 0, "root");
}

static void unknown_names_and_bad_numbers_are_refused(void)
{
	static const char *const bad[] = {
		"no-such-user-of-rasterd", "", "-1", "12x", "7 ", " 7", "+7", "2147483648",
		"99999999999999999999"};
	struct access_list a = {0};

	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		CHECK(access_allow_uid(&a, bad[i]) == -EINVAL, "user '%s'", bad[i]);
		CHECK(access_allow_gid(&a, bad[i]) == -EINVAL, "group '%s'", bad[i]);
	}
	CHECK(a.nuids == 0 && a.ngids == 0, "%zu uids, %zu gids added", a.nuids, a.ngids);
}

static void a_full_list_refuses_more(void)
{
	struct access_list a = {0};
	char id[16];
	int ret = 0;

	for (int i = 0; i < ACCESS_MAX_IDS && ret == 0; i++) {
		snprintf(id, sizeof(id), "%d", 1000 + i);
		ret = access_allow_uid(&a, id) | access_allow_gid(&a, id);
	}
	CHECK(ret == 0 && a.nuids == ACCESS_MAX_IDS && a.ngids == ACCESS_MAX_IDS, "%d ids each",
	      ACCESS_MAX_IDS);
	CHECK(access_allow_uid(&a, "7") == -ENOSPC && a.nuids == ACCESS_MAX_IDS,
	      "uid past the end");
	CHECK(access_allow_gid(&a, "7") == -ENOSPC && a.ngids == ACCESS_MAX_IDS,
	      "gid past the end");
}

static int send_fd(int via, int fd)
{
	char cbuf[CMSG_SPACE(sizeof(int))] = {0};
	char byte = 0;
	struct iovec iov = {&byte, 1};
	struct msghdr m = {.msg_iov = &iov,
			   .msg_iovlen = 1,
			   .msg_control = cbuf,
			   .msg_controllen = sizeof(cbuf)};
	struct cmsghdr *cm = CMSG_FIRSTHDR(&m);

	cm->cmsg_level = SOL_SOCKET;
	cm->cmsg_type = SCM_RIGHTS;
	cm->cmsg_len = CMSG_LEN(sizeof(int));
	memcpy(CMSG_DATA(cm), &fd, sizeof(int));
	return sendmsg(via, &m, 0) == 1 ? 0 : -1;
}

static int recv_fd(int via)
{
	char cbuf[CMSG_SPACE(sizeof(int))] = {0};
	char byte;
	struct iovec iov = {&byte, 1};
	struct msghdr m = {.msg_iov = &iov,
			   .msg_iovlen = 1,
			   .msg_control = cbuf,
			   .msg_controllen = sizeof(cbuf)};
	struct cmsghdr *cm;
	int fd = -1;

	if (recvmsg(via, &m, MSG_CMSG_CLOEXEC) != 1)
		return -1;
	cm = CMSG_FIRSTHDR(&m);
	if (cm && cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SCM_RIGHTS)
		memcpy(&fd, CMSG_DATA(cm), sizeof(int));
	return fd;
}

/* As another user: a socketpair (its credentials are its maker's), one end sent back. */
static void child_as_peer(int via)
{
	gid_t group = PEER_GROUP;
	int sv[2];

	if (setgroups(1, &group) < 0 || setgid(PEER_GID) < 0 || setuid(PEER_UID) < 0 ||
	    socketpair(AF_UNIX, SOCK_STREAM, 0, sv) < 0 || send_fd(via, sv[0]) < 0)
		_exit(1);
	_exit(0);
}

/* Our own first supplementary group that is not our gid, or (gid_t)-1. */
static gid_t own_other_group(void)
{
	gid_t groups[64];
	int n = getgroups(64, groups);

	for (int i = 0; i < n; i++) {
		if (groups[i] != getgid())
			return groups[i];
	}
	return (gid_t)-1;
}

/*
 * A connected socket whose peer is another user (as root) or this
 * process (otherwise): 0, or -1 when none could be made.
 */
static int peer_socket(struct peer *p)
{
	int via[2], status = -1;
	pid_t pid;

	if (geteuid() != 0) {
		int sv[2];

		if (socketpair(AF_UNIX, SOCK_STREAM, 0, sv) < 0)
			return -1;
		close(sv[1]);
		*p = (struct peer){sv[0], getuid(), getgid(), own_other_group()};
		return 0;
	}
	if (socketpair(AF_UNIX, SOCK_STREAM, 0, via) < 0)
		return -1;
	pid = fork();
	if (pid == 0)
		child_as_peer(via[1]);
	close(via[1]);
	*p = (struct peer){pid > 0 ? recv_fd(via[0]) : -1, PEER_UID, PEER_GID, PEER_GROUP};
	close(via[0]);
	if (pid > 0)
		waitpid(pid, &status, 0);
	if (p->fd >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0)
		return 0;
	if (p->fd >= 0)
		close(p->fd);
	return -1;
}

static void peer_is_let_in_by_uid_gid_or_group_only(void)
{
	struct access_list a = {0};
	struct peer p;
	uid_t uid = 0;
	bool made = peer_socket(&p) == 0;

	CHECK(made, "a peer socket");
	if (!made)
		return;
	CHECK(p.uid != 0, "the peer is not root");
	CHECK(!access_check(&a, p.fd, &uid) && uid == p.uid, "nobody listed: refused (uid %u)",
	      (unsigned)uid);
	a.uids[a.nuids++] = p.uid + 1;
	a.gids[a.ngids++] = p.gid + 1;
	CHECK(!access_check(&a, p.fd, &uid), "others listed: refused");
	a.uids[a.nuids++] = p.uid;
	CHECK(access_check(&a, p.fd, &uid) && uid == p.uid, "its uid listed: allowed");
	a = (struct access_list){.gids = {p.gid}, .ngids = 1};
	CHECK(access_check(&a, p.fd, &uid), "its gid listed: allowed");
	if (p.group != (gid_t)-1) {
		a = (struct access_list){.gids = {p.group}, .ngids = 1};
		CHECK(access_check(&a, p.fd, &uid), "its supplementary group %u listed: allowed",
		      (unsigned)p.group);
	}
	close(p.fd);
}

static void root_always_and_no_socket_never(void)
{
	struct access_list a = {0};
	int sv[2], pipefd[2];
	uid_t uid = 0;

	CHECK(socketpair(AF_UNIX, SOCK_STREAM, 0, sv) == 0 && pipe(pipefd) == 0, "setup");
	CHECK(access_check(&a, sv[0], &uid) == (getuid() == 0) && uid == getuid(),
	      "this process (uid %u) with nobody listed: allowed only if root", (unsigned)getuid());
	CHECK(!access_check(&a, pipefd[0], &uid) && uid == (uid_t)-1,
	      "a pipe has no peer to allow");
	close(sv[0]);
	close(sv[1]);
	close(pipefd[0]);
	close(pipefd[1]);
}

/* The default is the group of the socket file (made PEER_GROUP's when we may). */
static void default_is_the_socket_files_group(void)
{
	char dir[] = "/tmp/rasterd-access-XXXXXX";
	struct sockaddr_un addr = {.sun_family = AF_UNIX};
	struct access_list a = {0}, set = {.uids = {4242}, .nuids = 1};
	struct stat st = {0};
	int fd = socket(AF_UNIX, SOCK_STREAM, 0);

	CHECK(fd >= 0 && mkdtemp(dir), "setup");
	snprintf(addr.sun_path, sizeof(addr.sun_path), "%s/sock", dir);
	CHECK(bind(fd, (struct sockaddr *)&addr, sizeof(addr)) == 0, "bind");
	if (geteuid() == 0)
		CHECK(chown(addr.sun_path, (uid_t)-1, PEER_GROUP) == 0, "chown");
	CHECK(stat(addr.sun_path, &st) == 0, "stat");
	access_default(&a, fd);
	CHECK(a.nuids == 0 && a.ngids == 1 && a.gids[0] == st.st_gid, "group %u, not %u",
	      (unsigned)(a.ngids ? a.gids[0] : 0), (unsigned)st.st_gid);
	access_default(&set, fd);
	CHECK(set.nuids == 1 && set.ngids == 0, "a list given is kept as it is");
	unlink(addr.sun_path);
	rmdir(dir);
	close(fd);
}

int main(void)
{
	log_set_level(LOG_LEVEL_ERROR);
	RUN(numbers_are_taken_as_they_are);
	RUN(names_are_looked_up);
	RUN(unknown_names_and_bad_numbers_are_refused);
	RUN(a_full_list_refuses_more);
	RUN(peer_is_let_in_by_uid_gid_or_group_only);
	RUN(root_always_and_no_socket_never);
	RUN(default_is_the_socket_files_group);
	return check_done();
}
