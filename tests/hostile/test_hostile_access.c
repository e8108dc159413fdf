// SPDX-License-Identifier: MIT
/*
 * Access control of the real daemon: the socket's mode and group as asked,
 * the file mode keeping other users out, the SO_PEERCRED allow-list
 * refusing a peer the mode lets in (ERROR {0, STATE} then close) and
 * admitting --allow-uid users and --allow-gid members (supplementary groups
 * too), and --user dropping every privilege once the display is open.
 * Switching uid needs root: as another user these tests are skipped.
 */
#include <errno.h>
#include <grp.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "probe_check.h"

#define NOBODY 65534 /* Debian's nobody and nogroup */
#define OTHER_UID 65533
#define EXTRA_GID 4242

/* What a peer saw, as the child's exit status. */
enum outcome { WELCOMED, CONNECT_DENIED, REFUSED, OTHER };

static const char *const outcome_names[] = {"welcomed", "connect denied", "refused", "other"};

static enum outcome try_hello(const char *path)
{
	struct daemon fake;
	struct client *c;
	struct proto_hello h = {PROTO_VERSION};
	struct proto_event ev;
	bool refused;

	memset(&fake, 0, sizeof(fake));
	snprintf(fake.socket, sizeof(fake.socket), "%s", path);
	c = client_connect(&fake);
	if (!c)
		return errno == EACCES ? CONNECT_DENIED : OTHER;
	client_send(c, PROTO_HELLO, 0, &h, sizeof(h), NULL, 0);
	if (client_next_event(c, &ev, 5000) != 1)
		return OTHER;
	if (ev.opcode == PROTO_WELCOME)
		return WELCOMED;
	refused = ev.opcode == PROTO_ERROR && ev.u.error.e.request == 0 &&
		  ev.u.error.e.code == PROTO_ERR_STATE && client_next_event(c, &ev, 5000) == 0;
	return refused ? REFUSED : OTHER;
}

/* Connect and say HELLO as uid/gid with the given supplementary groups. */
static enum outcome hello_as(const struct daemon *d, uid_t uid, gid_t gid, const gid_t *groups,
			     size_t ngroups)
{
	pid_t pid = fork();
	int status;

	if (pid == 0) {
		if (setgroups(ngroups, groups) < 0 || setresgid(gid, gid, gid) < 0 ||
		    setresuid(uid, uid, uid) < 0)
			_exit(OTHER);
		_exit(try_hello(d->socket));
	}
	if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status))
		return OTHER;
	return (enum outcome)WEXITSTATUS(status);
}

static int start(struct daemon *d, const char *const *extra)
{
	if (daemon_start(d, "32x32", extra) < 0)
		return -1;
	/* mkdtemp made it 0700; let other users reach the socket so its own mode decides. */
	return chmod(d->dir, 0755);
}

static void expect(const struct daemon *d, uid_t uid, gid_t gid, const gid_t *groups, size_t n,
		   enum outcome want, const char *who)
{
	enum outcome got = hello_as(d, uid, gid, groups, n);

	CHECK(got == want, "%s: %s, expected %s", who, outcome_names[got], outcome_names[want]);
}

static void stop(struct daemon *d)
{
	CHECK(daemon_stop(d) == 0, "daemon did not exit with status 0");
}

static const char *nogroup_name(void)
{
	struct group *g = getgrgid(NOBODY);

	return g ? g->gr_name : "nogroup";
}

static void socket_mode_and_group_applied(void)
{
	const char *extra[] = {"--socket-mode", "0620", "--socket-group", nogroup_name(), NULL};
	struct daemon d;
	struct stat st;

	CHECK(start(&d, extra) == 0, "start");
	CHECK(stat(d.socket, &st) == 0, "stat");
	CHECK((st.st_mode & 07777) == 0620, "mode %o", (unsigned)(st.st_mode & 07777));
	CHECK(st.st_gid == NOBODY, "group %u", (unsigned)st.st_gid);
	stop(&d);
}

static void other_user_kept_out_by_mode(void)
{
	struct daemon d;

	CHECK(start(&d, NULL) == 0, "start");
	expect(&d, NOBODY, NOBODY, NULL, 0, CONNECT_DENIED, "nobody, socket 0660 root:root");
	expect(&d, 0, 0, NULL, 0, WELCOMED, "root");
	stop(&d);
}

static void other_user_refused_by_peercred(void)
{
	const char *extra[] = {"--socket-mode", "0666", NULL};
	struct daemon d;
	struct probe p;

	CHECK(start(&d, extra) == 0, "start");
	expect(&d, NOBODY, NOBODY, NULL, 0, REFUSED, "nobody, socket 0666");
	CHECK(probe_open(&p, &d) == 0, "root's probe after a refusal");
	probe_checked(&p, 0, "of root after a refusal");
	probe_close(&p);
	stop(&d);
}

static void allow_uid_admits_that_user_only(void)
{
	const char *extra[] = {"--socket-mode", "0666", "--allow-uid", "65534", NULL};
	struct daemon d;

	CHECK(start(&d, extra) == 0, "start");
	expect(&d, NOBODY, NOBODY, NULL, 0, WELCOMED, "nobody, allowed");
	expect(&d, OTHER_UID, OTHER_UID, NULL, 0, REFUSED, "uid 65533, not allowed");
	stop(&d);
}

static void allow_gid_admits_supplementary_members(void)
{
	const char *extra[] = {"--socket-mode", "0666", "--allow-gid", "4242", NULL};
	const gid_t extra_gid = EXTRA_GID;
	struct daemon d;

	CHECK(start(&d, extra) == 0, "start");
	expect(&d, NOBODY, NOBODY, &extra_gid, 1, WELCOMED, "nobody in group 4242");
	expect(&d, NOBODY, EXTRA_GID, NULL, 0, WELCOMED, "nobody with primary group 4242");
	expect(&d, NOBODY, NOBODY, NULL, 0, REFUSED, "nobody, no group 4242");
	stop(&d);
}

static void default_allows_the_socket_group(void)
{
	const char *extra[] = {"--socket-group", nogroup_name(), NULL};
	struct daemon d;

	CHECK(start(&d, extra) == 0, "start");
	expect(&d, OTHER_UID, NOBODY, NULL, 0, WELCOMED, "a member of the socket's group");
	expect(&d, OTHER_UID, OTHER_UID, NULL, 0, CONNECT_DENIED, "not a member");
	stop(&d);
}

/* Uid, Gid and Groups lines of /proc/PID/status, one string. */
static void proc_ids(pid_t pid, char *out, size_t cap)
{
	char path[64], line[256];
	FILE *f;

	snprintf(path, sizeof(path), "/proc/%d/status", (int)pid);
	f = fopen(path, "r");
	out[0] = '\0';
	while (f && fgets(line, sizeof(line), f)) {
		if (!strncmp(line, "Uid:", 4) || !strncmp(line, "Gid:", 4) ||
		    !strncmp(line, "Groups:", 7))
			strncat(out, line, cap - strlen(out) - 1);
	}
	if (f)
		fclose(f);
}

static void user_drops_privileges_after_opening(void)
{
	const char *extra[] = {"--user", "65534", NULL};
	char ids[512], want[128];
	struct daemon d;
	struct probe p;

	CHECK(start(&d, extra) == 0, "start");
	/* The socket accepts before the display is open; a frame shows the drop is done. */
	CHECK(probe_open(&p, &d) == 0, "no probe after the drop");
	probe_checked(&p, 0, "after the drop");
	proc_ids(d.pid, ids, sizeof(ids));
	snprintf(want, sizeof(want), "Uid:\t%d\t%d\t%d\t%d\nGid:\t%d\t%d\t%d\t%d\nGroups:\t%d",
		 NOBODY, NOBODY, NOBODY, NOBODY, NOBODY, NOBODY, NOBODY, NOBODY, NOBODY);
	CHECK(strncmp(ids, want, strlen(want)) == 0, "daemon runs with\n%s", ids);
	probe_close(&p);
	stop(&d);
}

int main(void)
{
	if (geteuid() != 0) {
		printf("ok - access control # SKIP needs root to switch users\n");
		return 0;
	}
	signal(SIGPIPE, SIG_IGN);
	RUN(socket_mode_and_group_applied);
	RUN(other_user_kept_out_by_mode);
	RUN(other_user_refused_by_peercred);
	RUN(allow_uid_admits_that_user_only);
	RUN(allow_gid_admits_supplementary_members);
	RUN(default_allows_the_socket_group);
	RUN(user_drops_privileges_after_opening);
	return check_done();
}
