// SPDX-License-Identifier: MIT
/*
 * rasterctl as a program against a fake daemon on a listening socket: the
 * requests its command line turns into, what it prints, its exit status,
 * and how it names a refused request. The binary is the one beside this program's
 * directory ($(B)/rasterctl).
 */
#include <fcntl.h>
#include <libgen.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/un.h>
#include <sys/wait.h>

#include "../check.h"
#include "client_peer.h"

struct run {
	char sock[108];
	int lfd;
	int fd;		/* the accepted connection */
	int err;	/* read end of rasterctl's stderr */
	int out;	/* and of its stdout */
	char printed[1024];	/* its stdout, once finished */
	pid_t pid;
};

static void tool_path(char *buf, size_t cap)
{
	char self[400];
	ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);

	self[n > 0 ? n : 0] = '\0';
	snprintf(buf, cap, "%s/../rasterctl", dirname(self));
}

/* Listen, start rasterctl --socket SOCK with args, accept its connection. */
static bool start(struct run *r, const char *const *args, size_t n)
{
	struct sockaddr_un a = { .sun_family = AF_UNIX };
	struct pollfd p[2];
	char tool[512];
	const char *argv[48] = { "rasterctl", "--socket", r->sock };
	int pipefd[2], outfd[2];

	snprintf(r->sock, sizeof(r->sock), "/tmp/rd-ctl-%d.sock", (int)getpid());
	strcpy(a.sun_path, r->sock);
	unlink(r->sock);
	r->lfd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
	if (bind(r->lfd, (struct sockaddr *)&a, sizeof(a)) || listen(r->lfd, 1) || pipe(pipefd) ||
	    pipe(outfd))
		return false;
	tool_path(tool, sizeof(tool));
	for (size_t i = 0; i < n && i < 44; i++)
		argv[3 + i] = args[i];
	r->pid = fork();
	if (r->pid == 0) {
		dup2(pipefd[1], 2);
		dup2(outfd[1], 1);
		execv(tool, (char *const *)argv);
		_exit(127);
	}
	close(pipefd[1]);
	close(outfd[1]);
	r->err = pipefd[0];
	r->out = outfd[0];
	/* it connects, or it complains (or exits) without connecting */
	p[0] = (struct pollfd){ .fd = r->lfd, .events = POLLIN };
	p[1] = (struct pollfd){ .fd = r->err, .events = POLLIN };
	r->fd = -1;
	if (poll(p, 2, 10000) > 0 && (p[0].revents & POLLIN))
		r->fd = accept(r->lfd, NULL, NULL);
	return r->fd >= 0;
}

/* The whole of what fd carries until it closes, NUL-terminated, into buf. */
static void read_rest(int fd, char *buf, size_t cap)
{
	size_t len = 0;
	ssize_t n;

	while (len < cap - 1 && (n = read(fd, buf + len, cap - 1 - len)) > 0)
		len += (size_t)n;
	buf[len] = '\0';
	close(fd);
}

/* Wait for rasterctl; its exit status (-1 if it did not exit), stderr in buf, stdout in r. */
static int finish(struct run *r, char *buf, size_t cap)
{
	int status = -1;

	if (r->fd >= 0)
		close(r->fd);
	waitpid(r->pid, &status, 0);
	read_rest(r->err, buf, cap);
	read_rest(r->out, r->printed, sizeof(r->printed));
	close(r->lfd);
	unlink(r->sock);
	return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static bool expect(struct run *r, uint16_t op, struct proto_request *req)
{
	static uint32_t buf[PROTO_MAX_MESSAGE / 4];

	return peer_read(r->fd, buf, sizeof(buf), req) == PROTO_ERR_NONE && req->opcode == op;
}

static void welcome(struct run *r)
{
	struct proto_welcome w = peer_welcome();
	struct proto_request req;

	if (expect(r, PROTO_HELLO, &req))
		peer_send(r->fd, PROTO_WELCOME, 0, &w, sizeof(w), NULL, 0);
}

/* Answer the SYNC that rasterctl ends with. */
static bool answer_sync(struct run *r)
{
	struct proto_request req;
	struct proto_sync_done s;

	if (!expect(r, PROTO_SYNC, &req))
		return false;
	s.token = req.u.sync.token;
	return peer_send(r->fd, PROTO_SYNC_DONE, 0, &s, sizeof(s), NULL, 0);
}

static void test_commands_become_requests(void)
{
	static const char *const args[] = {
		"clear", "0xff000040", "line", "0", "0", "10", "5.5",
		"poly", "0", "0", "4", "0", "4", "4", "present",
	};
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, sizeof(args) / sizeof(args[0])))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_CLEAR, &q) && q.u.clear.argb == 0xff000040, "clear");
	CHECK(expect(&r, PROTO_LINE, &q) && q.u.line.b.x == 10 && q.u.line.b.y == 5.5f, "line");
	CHECK(expect(&r, PROTO_POLYGON, &q) && q.u.polygon.ncontours == 1 &&
		      q.u.polygon.npoints == 3 &&
		      proto_points_get(q.u.polygon.pts, proto_request_f64(&q), 2).y == 4,
	      "poly");
	CHECK(expect(&r, PROTO_PRESENT, &q), "present");
	CHECK(answer_sync(&r), "a final sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
}

static void test_unpresented_drawing_is_presented(void)
{
	static const char *const args[] = { "rect", "1", "2", "3", "4" };
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, 5))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_RECT, &q) && q.u.rect.w == 3, "rect");
	CHECK(expect(&r, PROTO_PRESENT, &q), "presented at the end");
	CHECK(answer_sync(&r), "sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
}

static void test_refusal_names_the_argument(void)
{
	static const char *const args[] = { "color", "0xffffffff", "rect", "0", "0", "-1", "1" };
	struct proto_error_event e = { 3, PROTO_ERR_BAD_VALUE, 8 };
	struct proto_request q;
	uint32_t buf[16];
	struct run r;
	char err[512];

	if (!start(&r, args, 7))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_SET_COLOR, &q), "color");
	/* the fake daemon refuses what proto refuses, like the daemon */
	CHECK(peer_read(r.fd, buf, sizeof(buf), &q) == PROTO_ERR_BAD_VALUE &&
	      q.opcode == PROTO_RECT, "a rect proto refuses");
	peer_send(r.fd, PROTO_ERROR, 0, &e, sizeof(e), "negative", 8);
	CHECK(expect(&r, PROTO_PRESENT, &q) && answer_sync(&r), "present, sync");
	CHECK(finish(&r, err, sizeof(err)) == 1, "exit 1");
	CHECK(strstr(err, "argument 5") && strstr(err, "negative"), "stderr: %s", err);
}

static void test_snapshot_of_a_rectangle(void)
{
	static const uint8_t png_magic[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
	struct proto_snapshot_data d = { 0, 2, 2, 1, 2, 1 };
	uint32_t px[2] = { 0x00ff0000, 0x0000ff00 };
	struct proto_request q;
	uint8_t head[8] = { 0 };
	struct run r;
	char err[512], png[64];
	const char *const args[] = {"snapshot", png, "-1", "2", "3", "1"};
	int fd;

	/* of this process, so that two runs of the suite side by side do not share it */
	snprintf(png, sizeof(png), "/tmp/rd-ctl-%d.png", (int)getpid());
	unlink(args[1]);
	if (!start(&r, args, 6))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_SNAPSHOT, &q) && q.u.snapshot.x == -1 && q.u.snapshot.y == 2 &&
	      q.u.snapshot.w == 3 && q.u.snapshot.h == 1, "snapshot request");
	/* clipped by the display: 2 x 1 at (0, 2) */
	peer_send(r.fd, PROTO_SNAPSHOT_DATA, PROTO_SNAPSHOT_LAST, &d, sizeof(d), px, sizeof(px));
	CHECK(answer_sync(&r), "sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
	fd = open(args[1], O_RDONLY);
	CHECK(fd >= 0 && read(fd, head, 8) == 8 && !memcmp(head, png_magic, 8), "a PNG file");
	if (fd >= 0)
		close(fd);
	unlink(args[1]);
}

static void test_parse_error_before_connecting(void)
{
	static const char *const args[] = { "line", "0", "0", "x", "1" };
	struct run r;
	char err[512];

	CHECK(!start(&r, args, 5), "never connects");
	CHECK(finish(&r, err, sizeof(err)) == 1, "exit 1");
	CHECK(strstr(err, "'x'") != NULL, "names the word: %s", err);
}

static void test_mesh_and_depth_commands(void)
{
	static const char *const args[] = {
		"depth", "on", "lequal", "nowrite", "cleardepth", "0.5", "freebuffers", "depth",
		"method", "tessellate", "mesh", "strip", "0,0,0xff0000", "10,0,0x00ff00",
		"0,10,0x800000ff", "|", "2", "1", "0", "triangle", "0", "0", "0xffffff", "4", "0",
		"0x000000", "0", "4", "0x808080",
	};
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, sizeof(args) / sizeof(args[0])))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_SET_DEPTH, &q) && q.u.set_depth.enable == 1 &&
		      q.u.set_depth.func == PROTO_DEPTH_LEQUAL && q.u.set_depth.write == 0,
	      "depth");
	CHECK(expect(&r, PROTO_CLEAR_DEPTH, &q) && q.u.clear_depth.z == 0.5f, "cleardepth");
	CHECK(expect(&r, PROTO_FREE_BUFFERS, &q) && q.u.free_buffers.buffers == PROTO_BUFFER_DEPTH,
	      "freebuffers");
	CHECK(expect(&r, PROTO_SET_FILL_METHOD, &q) &&
		      q.u.set_fill_method.method == PROTO_METHOD_TESSELLATE,
	      "method");
	CHECK(expect(&r, PROTO_MESH, &q) && q.u.mesh.m.topology == PROTO_TOPO_STRIP &&
		      q.u.mesh.m.attrs == PROTO_VERTEX_COLOR && q.u.mesh.m.nvertices == 3 &&
		      q.u.mesh.m.nindices == 3 && proto_index_get(&q, 0) == 2 &&
		      proto_vertex_get(&q, 1).x == 10 && proto_vertex_get(&q, 2).color == 0x800000ff,
	      "mesh");
	CHECK(expect(&r, PROTO_MESH, &q) && q.u.mesh.m.topology == PROTO_TOPO_LIST &&
		      q.u.mesh.m.nvertices == 3 && q.u.mesh.m.nindices == 0 &&
		      proto_vertex_get(&q, 1).color == 0xff000000 && proto_vertex_get(&q, 2).y == 4,
	      "triangle");
	CHECK(expect(&r, PROTO_PRESENT, &q) && answer_sync(&r), "present, sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
}

/* TESSELLATE answered with two triangles: printed one per line, six numbers each. */
static void test_tessellate_prints_triangles(void)
{
	static const char *const args[] = {"tessellate", "0", "0", "10", "0", "10", "10",
					   "0", "10.1"};
	const double c[12] = {0, 0, 10, 0, 10, 10, 0, 0, 10, 10, 0, 10.1};
	struct proto_triangles t = {2, 2, 2, 0};
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, sizeof(args) / sizeof(args[0])))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_TESSELLATE, &q) && q.u.polygon.ncontours == 1 &&
		      q.u.polygon.npoints == 4 && proto_request_f64(&q) &&
		      proto_points_get(q.u.polygon.pts, true, 3).y == 10.1,
	      "tessellate, 10.1 as float64");
	peer_send(r.fd, PROTO_TRIANGLES, PROTO_TRIANGLES_LAST, &t, sizeof(t), c, sizeof(c));
	CHECK(answer_sync(&r), "sync, with no present");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
	CHECK(!strcmp(r.printed, "0 0 10 0 10 10\n0 0 10 10 0 10.1\n"), "stdout: %s", r.printed);
}

static void test_tessellate_refused(void)
{
	static const char *const args[] = {"tessellate", "0", "0", "1e300", "0", "0", "1"};
	struct proto_error_event e = {2, PROTO_ERR_LIMIT, 9};
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, sizeof(args) / sizeof(args[0])))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_TESSELLATE, &q), "tessellate");
	peer_send(r.fd, PROTO_ERROR, 0, &e, sizeof(e), "too large", 9);
	CHECK(answer_sync(&r), "sync");
	CHECK(finish(&r, err, sizeof(err)) == 1, "exit 1");
	CHECK(strstr(err, "argument 3") && strstr(err, "tessellate refused") &&
		      strstr(err, "too large"),
	      "stderr: %s", err);
	CHECK(r.printed[0] == '\0', "nothing printed: %s", r.printed);
}

static void test_unknown_values_list_the_known(void)
{
	static const char *const args[] = {"method", "spans"};
	struct run r;
	char err[512];

	CHECK(!start(&r, args, 2), "never connects");
	CHECK(finish(&r, err, sizeof(err)) == 1, "exit 1");
	CHECK(strstr(err, "'spans'") && strstr(err, "scanline, tessellate"), "stderr: %s", err);
}

int main(void)
{
	signal(SIGPIPE, SIG_IGN);
	RUN(test_commands_become_requests);
	RUN(test_unpresented_drawing_is_presented);
	RUN(test_refusal_names_the_argument);
	RUN(test_snapshot_of_a_rectangle);
	RUN(test_parse_error_before_connecting);
	RUN(test_mesh_and_depth_commands);
	RUN(test_tessellate_prints_triangles);
	RUN(test_tessellate_refused);
	RUN(test_unknown_values_list_the_known);
	return check_done();
}
