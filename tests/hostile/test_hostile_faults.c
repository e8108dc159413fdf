// SPDX-License-Identifier: MIT
/*
 * Faults and load: SIGTERM under heavy drawing (exit 0, socket removed, and
 * under check-valgrind no leak), signals that interrupt the daemon's
 * syscalls, a mem file that cannot be set up at start (exit 1 with a log
 * line naming it) and one truncated while the daemon runs (each frame is
 * acknowledged but not shown, with a log line; the daemon lives on).
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "probe_check.h"

#define DRAWERS 6

/* Draw antialiased stars and present, as fast as the daemon takes them, until cut off. */
static void drawer(const struct daemon *d, int seed)
{
	struct client *c = client_open(d);
	struct proto_point pts[64];
	struct proto_polyline pl = {64};
	uint32_t polygon[2] = {1, 64}; /* one contour of 64 points */

	if (!c)
		_exit(1);
	for (int i = 0; i < 64; i++)
		pts[i] = (struct proto_point){32 + 40 * cosf(i * 2.9f + seed),
					      24 + 30 * sinf(i * 2.9f)};
	for (;;) {
		client_color(c, 0x80000000u | (uint32_t)rand());
		if (!client_send(c, PROTO_POLYGON, 0, polygon, sizeof(polygon), pts, sizeof(pts)) ||
		    !client_send(c, PROTO_POLYLINE, PROTO_POLYLINE_CLOSED, &pl, sizeof(pl), pts,
				 sizeof(pts)) ||
		    !client_send(c, PROTO_PRESENT, 0, NULL, 0, NULL, 0))
			break;
	}
	_exit(0);
}

static void sigterm_under_load_exits_cleanly(void)
{
	const char *extra[] = {"--max-clients", "16", NULL};
	pid_t kids[DRAWERS];
	struct daemon d;
	struct probe p;

	CHECK(daemon_start(&d, "64x48", extra) == 0, "start");
	for (int i = 0; i < DRAWERS; i++) {
		kids[i] = fork();
		if (kids[i] == 0)
			drawer(&d, i);
	}
	CHECK(probe_open(&p, &d) == 0, "probe under load");
	probe_checked(&p, 0, "under load");
	usleep(300000);
	CHECK(daemon_signal_wait(&d, SIGTERM) == 0, "exit status under load not 0");
	CHECK(access(d.socket, F_OK) != 0, "socket file left behind");
	for (int i = 0; i < DRAWERS; i++) {
		int status = -1;

		if (kids[i] > 0)
			waitpid(kids[i], &status, 0);
		CHECK(WIFEXITED(status), "drawer %d did not see the daemon go (status %#x)", i,
		      status);
	}
	probe_close(&p);
	daemon_cleanup(&d);
}

/* Stop/continue the daemon and send it ignored signals, all the time. */
static void pester(pid_t pid)
{
	for (;;) {
		kill(pid, SIGSTOP);
		kill(pid, SIGCONT);
		kill(pid, SIGWINCH);
		kill(pid, SIGCHLD);
		kill(pid, SIGURG);
		usleep(200);
	}
}

static void interrupted_syscalls_are_resumed(void)
{
	struct daemon d;
	struct probe p;
	pid_t pid;
	int lost = 0, late = 0;

	CHECK(daemon_start(&d, "64x48", NULL) == 0 && probe_open(&p, &d) == 0, "start");
	pid = fork();
	if (pid == 0)
		pester(d.pid);
	for (int i = 0; i < 200; i++) {
		int ret = probe_frame(&p);

		lost += ret < 0;
		late += ret == PROBE_LATE;
	}
	kill(pid, SIGKILL);
	waitpid(pid, NULL, 0);
	kill(d.pid, SIGCONT);
	CHECK(lost == 0, "%d of 200 frames lost under signals", lost);
	CHECK_TIME(late == 0, "%d of 200 frames late under signals", late);
	CHECK(client_sync(p.c) == 0, "connection broken by signals");
	probe_close(&p);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit with status 0");
}

/* Run the daemon on a mem file that cannot work: its exit status, its stderr in log. */
static int run_on(const char *mem, const char *sock, char *log, size_t cap)
{
	int out[2], status = -1;
	ssize_t n, len = 0;
	pid_t pid;

	if (pipe(out) < 0)
		return -1;
	pid = fork();
	if (pid == 0) {
		dup2(out[1], 2);
		execl(RASTERD_BIN, RASTERD_BIN, "--backend", "mem:32x32", "--mem-file", mem,
		      "--socket", sock, (char *)NULL);
		_exit(127);
	}
	close(out[1]);
	while ((n = read(out[0], log + len, cap - 1 - (size_t)len)) > 0)
		len += n;
	log[len] = '\0';
	close(out[0]);
	waitpid(pid, &status, 0);
	return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static void unusable_mem_file_fails_start(void)
{
	static const char *const files[] = {"/nonexistent/rasterd/fb", "/tmp", "/dev/null"};
	char dir[] = "/tmp/rasterd-fault-XXXXXX", sock[64], log[4096];

	CHECK(mkdtemp(dir) != NULL, "mkdtemp: %s", strerror(errno));
	snprintf(sock, sizeof(sock), "%s/sock", dir);
	for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
		int status = run_on(files[i], sock, log, sizeof(log));

		CHECK(status == 1, "%s: exit status %d, expected 1", files[i], status);
		CHECK(strstr(log, "error: mem backend: ") && strstr(log, files[i]),
		      "%s: no log line naming it:\n%s", files[i], log);
	}
	CHECK(access(sock, F_OK) != 0, "socket left behind");
	CHECK(rmdir(dir) == 0, "%s: %s", dir, strerror(errno));
}

/* The daemon's stderr into a file of ours while it starts. */
static int start_logged(struct daemon *d, char *log_path)
{
	int saved = dup(2), fd = mkstemp(log_path), ret;

	if (fd < 0 || saved < 0)
		return -1;
	dup2(fd, 2);
	ret = daemon_start(d, "64x48", NULL);
	dup2(saved, 2);
	close(saved);
	close(fd);
	return ret;
}

static bool file_has(const char *path, const char *text)
{
	char buf[8192];
	int fd = open(path, O_RDONLY);
	ssize_t n = fd >= 0 ? read(fd, buf, sizeof(buf) - 1) : -1;

	if (fd >= 0)
		close(fd);
	if (n < 0)
		return false;
	buf[n] = '\0';
	return strstr(buf, text) != NULL;
}

static void truncated_mem_file_drops_frames(void)
{
	char log_path[] = "/tmp/rasterd-fault-log-XXXXXX";
	struct daemon d;
	struct probe p;

	CHECK(start_logged(&d, log_path) == 0 && probe_open(&p, &d) == 0, "start");
	probe_checked(&p, 0, "before the truncation");
	CHECK(truncate(d.mem, 0) == 0, "truncate: %s", strerror(errno));
	client_clear(p.c, 0xff123456);
	CHECK(client_present_wait(p.c) != 0, "frame after the truncation not acknowledged");
	CHECK(client_sync(p.c) == 0, "connection broken by the failing display");
	CHECK(kill(d.pid, 0) == 0, "daemon died");
	CHECK(file_has(log_path, "was truncated"), "no log line about the truncated file");
	probe_close(&p);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit with status 0");
	unlink(log_path);
}

int main(void)
{
	signal(SIGPIPE, SIG_IGN);
	RUN(sigterm_under_load_exits_cleanly);
	RUN(interrupted_syscalls_are_resumed);
	RUN(unusable_mem_file_fails_start);
	RUN(truncated_mem_file_drops_frames);
	return check_done();
}
