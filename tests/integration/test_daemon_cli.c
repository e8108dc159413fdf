/* SPDX-License-Identifier: MIT */
/*
 * rasterd's command line and start-up: help and version, clear errors and
 * exit status 2 for bad options, a failing backend or a socket already
 * served, the RASTERD_SOCKET variable, the socket's file mode, and systemd
 * socket activation with readiness notification.
 */
#include <fcntl.h>
#include <grp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "harness.h"

static char out[8192];

static void help_and_version(void)
{
	CHECK(rasterd_run((const char *[]){"--help", NULL}, NULL, out, sizeof(out)) == 0,
	      "--help status");
	CHECK(strstr(out, "--backend") && strstr(out, "mem[") && strstr(out, "--socket"),
	      "--help does not list the options: %s", out);
	CHECK(rasterd_run((const char *[]){"--version", NULL}, NULL, out, sizeof(out)) == 0,
	      "--version");
	CHECK(strncmp(out, "rasterd ", 8) == 0, "--version says: %s", out);
}

static void bad_options_exit_2_with_a_reason(void)
{
	static const char *const cases[][3] = {
		{"--bogus", NULL, NULL},
		{"--backend", "nosuch", NULL},
		{"--max-clients", "0", NULL},
		{"--socket-mode", "999", NULL},
		{"--log-level", "loud", NULL},
		{"--backend", "fbdev", "--mem-file"},
		{"stray", NULL, NULL},
		{"--hello-timeout", "99", NULL},
		{"--hello-timeout", "60001", NULL},
		{"--max-clients-per-uid", "0", NULL},
	};

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		const char *args[5] = {cases[i][0], cases[i][1], cases[i][2], "x", NULL};
		int status;

		if (!cases[i][2])
			args[2] = NULL;
		status = rasterd_run(args, NULL, out, sizeof(out));
		CHECK(status == 2, "%s %s: status %d", cases[i][0], cases[i][1] ? cases[i][1] : "",
		      status);
		CHECK(strstr(out, "rasterd: "), "%s: no message: %s", cases[i][0], out);
	}
}

static void failing_backend_and_busy_socket(void)
{
	struct daemon d;
	char sock[160], mem[160], sock2[170];

	CHECK(daemon_start(&d, "32x32", NULL) == 0, "daemon");
	snprintf(sock, sizeof(sock), "%s", d.socket);
	snprintf(mem, sizeof(mem), "%s.2", d.mem);
	snprintf(sock2, sizeof(sock2), "%s.2", d.socket);
	CHECK(rasterd_run((const char *[]){"--backend", "mem:0x0", "--mem-file", mem, "--socket",
					   sock2, NULL},
			  NULL, out, sizeof(out)) == 1,
	      "bad mem size status");
	CHECK(access(sock2, F_OK) != 0, "socket left behind by a failed start");
	CHECK(strstr(out, "0x0"), "bad mem size not named: %s", out);
	/* Options after a ',' reach the backend as they do after ':,'. */
	for (int i = 0; i < 2; i++) {
		const char *spec = i ? "mem:,bogus" : "mem,bogus";

		CHECK(rasterd_run((const char *[]){"--backend", spec, "--mem-file", mem, "--socket",
						   sock2, NULL},
				  NULL, out, sizeof(out)) == 1,
		      "%s status", spec);
		CHECK(strstr(out, "'bogus'"), "%s: the word is not named: %s", spec, out);
	}
	CHECK(rasterd_run((const char *[]){"--backend", "mem:32x32", "--mem-file", mem, "--socket",
					   sock, NULL},
			  NULL, out, sizeof(out)) == 1,
	      "busy socket status");
	CHECK(strstr(out, "another daemon"), "busy socket not explained: %s", out);
	CHECK(access(sock, F_OK) == 0, "the running daemon's socket was removed");
	unlink(mem);
	CHECK(daemon_stop(&d) == 0, "daemon exit");
}

/* A display backend pointed at something else names what is wrong. */
static void wrong_kind_of_device(void)
{
	static const char *const cases[][3] = {
		{"fbdev[", "fbdev:/dev/null", "/dev/null is not a framebuffer device"},
		{"drm[", "drm:/dev/null", "/dev/null is not a DRM device"},
	};
	char help[8192], sock[64] = "/tmp/rasterd-test-wrong-XXXXXX";

	CHECK(rasterd_run((const char *[]){"--help", NULL}, NULL, help, sizeof(help)) == 0,
	      "--help");
	CHECK(mkdtemp(sock) != NULL, "temporary directory");
	strcat(sock, "/s");
	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		if (!strstr(help, cases[i][0])) /* backend not built */
			continue;
		CHECK(rasterd_run(
			      (const char *[]){"--backend", cases[i][1], "--socket", sock, NULL},
			      NULL, out, sizeof(out)) == 1,
		      "%s: exit status", cases[i][1]);
		CHECK(strstr(out, cases[i][2]) != NULL, "%s: not said: %s", cases[i][1], out);
		CHECK(access(sock, F_OK) != 0, "%s: socket left behind", cases[i][1]);
	}
	*strrchr(sock, '/') = 0;
	rmdir(sock);
}

/*
 * RASTERD_SOCKET, --socket-mode and (as root) --socket-group, seen on the
 * socket file as soon as it exists; SIGINT ends the daemon cleanly.
 */
static void socket_from_environment_with_mode(void)
{
	/* root can give the socket any group; others only one of their own */
	struct group *g = geteuid() == 0 ? getgrnam("nogroup") : getgrgid(getegid());
	char group[64];
	char dir[] = "/tmp/rasterd-cli-XXXXXX", env[200], sock[160], mem[160];
	struct stat st;
	pid_t pid;
	int status = -1;

	CHECK(mkdtemp(dir) && g, "setup");
	snprintf(group, sizeof(group), "%s", g ? g->gr_name : "root");
	snprintf(sock, sizeof(sock), "%s/env.sock", dir);
	snprintf(mem, sizeof(mem), "%s/fb", dir);
	snprintf(env, sizeof(env), "RASTERD_SOCKET=%s", sock);
	pid = fork();
	if (pid == 0) {
		putenv(env);
		execl(RASTERD_BIN, RASTERD_BIN, "--backend", "mem:32x32", "--mem-file", mem,
		      "--socket-mode", "0640", "--log-level", "error", "--socket-group", group,
		      (char *)NULL);
		_exit(127);
	}
	for (int i = 0; i < HARNESS_TIMEOUT_MS / 10 && stat(sock, &st) < 0; i++)
		usleep(10000);
	CHECK(stat(sock, &st) == 0 && S_ISSOCK(st.st_mode), "no socket at $RASTERD_SOCKET");
	CHECK((st.st_mode & 0777) == 0640, "socket mode %o", (unsigned)(st.st_mode & 0777));
	CHECK(g && st.st_gid == g->gr_gid, "socket group %u", (unsigned)st.st_gid);
	kill(pid, SIGINT);
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "exit status %#x", status);
	CHECK(access(sock, F_OK) != 0, "socket left behind");
	unlink(mem);
	rmdir(dir);
}

static int unix_socket(int type, const char *path)
{
	struct sockaddr_un addr = {.sun_family = AF_UNIX};
	int fd = socket(AF_UNIX, type | SOCK_CLOEXEC, 0);

	snprintf(addr.sun_path, sizeof(addr.sun_path), "%s", path);
	if (fd < 0 || bind(fd, (struct sockaddr *)&addr, sizeof(addr)) < 0 ||
	    (type == SOCK_STREAM && listen(fd, 4) < 0)) {
		if (fd >= 0)
			close(fd);
		return -1;
	}
	return fd;
}

/* The child: the listening socket as fd 3 and the systemd variables naming this process. */
static void exec_activated(int listen_fd, const char *notify, const char *mem)
{
	char pid[32];

	dup2(listen_fd, 3);
	fcntl(3, F_SETFD, 0); /* dup2 onto itself keeps close-on-exec */
	snprintf(pid, sizeof(pid), "%d", (int)getpid());
	setenv("LISTEN_PID", pid, 1);
	setenv("LISTEN_FDS", "1", 1);
	setenv("NOTIFY_SOCKET", notify, 1);
	execl(RASTERD_BIN, RASTERD_BIN, "--backend", "mem:32x32", "--mem-file", mem, "--log-level",
	      "error", (char *)NULL);
	_exit(127);
}

/* Socket activation: serve the passed socket, say READY=1, leave the socket file alone. */
static void socket_activation_and_readiness(void)
{
	struct daemon d = {0};
	char notify[160], buf[256];
	int lfd, nfd, status = -1;
	struct client *c;
	ssize_t n;

	snprintf(d.dir, sizeof(d.dir), "/tmp/rasterd-sd-XXXXXX");
	CHECK(mkdtemp(d.dir), "mkdtemp");
	snprintf(d.socket, sizeof(d.socket), "%s/activated.sock", d.dir);
	snprintf(d.mem, sizeof(d.mem), "%s/fb", d.dir);
	snprintf(notify, sizeof(notify), "%s/notify", d.dir);
	lfd = unix_socket(SOCK_STREAM, d.socket);
	nfd = unix_socket(SOCK_DGRAM, notify);
	CHECK(lfd >= 0 && nfd >= 0, "sockets");
	d.pid = fork();
	if (d.pid == 0)
		exec_activated(lfd, notify, d.mem);
	close(lfd);
	n = recv(nfd, buf, sizeof(buf) - 1, 0);
	buf[n > 0 ? n : 0] = '\0';
	CHECK(strstr(buf, "READY=1"), "no READY=1 on NOTIFY_SOCKET: '%s'", buf);
	c = client_open(&d);
	CHECK(c && c->welcome.width == 32, "no handshake on the passed socket");
	client_close(c);
	kill(d.pid, SIGTERM);
	waitpid(d.pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "exit status %#x", status);
	CHECK(access(d.socket, F_OK) == 0, "the daemon removed systemd's socket file");
	close(nfd);
	unlink(notify);
	daemon_cleanup(&d);
}

int main(void)
{
	RUN(help_and_version);
	RUN(bad_options_exit_2_with_a_reason);
	RUN(failing_backend_and_busy_socket);
	RUN(wrong_kind_of_device);
	RUN(socket_from_environment_with_mode);
	RUN(socket_activation_and_readiness);
	return check_done();
}
