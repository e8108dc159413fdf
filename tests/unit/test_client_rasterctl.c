// SPDX-License-Identifier: MIT
/*
 * rasterctl as a program against a fake daemon on a listening socket: the
 * requests its command line turns into, what it prints, its exit status,
 * and how it names a refused request. PNG files written by libpng here are
 * uploaded as the texels they hold, inline or (large) in a sealed memfd,
 * drawn and freed; one that cannot be read stops rasterctl with the file
 * named before anything is drawn. The binary is the one beside this
 * program's directory ($(B)/rasterctl).
 */
#include <fcntl.h>
#include <libgen.h>
#include <math.h>
#include <png.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>

#include "../check.h"
#include "client_peer.h"
#include "rasterctl/color.h"
#include "rasterctl/scene.h"
#include "rasterctl/words.h"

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
	CHECK(strstr(err, "'spans'") && strstr(err, "scanline tessellate"), "stderr: %s", err);
}

/* Run rasterctl with options only (it never connects): its exit status, stderr in err. */
static int run_options(struct run *r, const char *const *args, size_t n, char *err, size_t cap)
{
	CHECK(!start(r, args, n), "%s connected", args[0]);
	return finish(r, err, cap);
}

/*
 * --version and -V print the build's VERSION, --help and -h the usage, to
 * stdout with status 0; an unknown option, or --socket without a path, is
 * status 2 with the usage on stderr and nothing on stdout.
 */
static void test_options(void)
{
	static const char *const version[] = {"--version", "-V"}, *const help[] = {"--help", "-h"};
	struct run r;
	char err[8192];

	for (int i = 0; i < 2; i++) {
		CHECK(run_options(&r, &version[i], 1, err, sizeof(err)) == 0 && !*err &&
			      !strcmp(r.printed, "rasterctl " MAKE_VERSION "\n"),
		      "%s: '%s', stderr '%s'", version[i], r.printed, err);
		CHECK(run_options(&r, &help[i], 1, err, sizeof(err)) == 0 && !*err &&
			      !strncmp(r.printed, "usage: rasterctl", 16),
		      "%s: '%.40s', stderr '%s'", help[i], r.printed, err);
	}
	CHECK(run_options(&r, (const char *[]){"--colour", "red"}, 2, err, sizeof(err)) == 2 &&
		      strstr(err, "unknown option '--colour'") && strstr(err, "usage: rasterctl") &&
		      !*r.printed,
	      "--colour: stderr '%.80s', stdout '%s'", err, r.printed);
	CHECK(run_options(&r, (const char *[]){"-x"}, 1, err, sizeof(err)) == 2 &&
		      strstr(err, "unknown option '-x'"),
	      "-x: %.80s", err);
	CHECK(run_options(&r, (const char *[]){"--socket"}, 1, err, sizeof(err)) == 2 &&
		      strstr(err, "a path must follow '--socket'"),
	      "--socket alone: %.80s", err);
}

/* Whether text is exactly the n lines of names, each ended by '\n'. */
static bool lines_are(const char *text, const char *const *names, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		size_t len = strlen(names[i]);

		if (strncmp(text, names[i], len) || text[len] != '\n')
			return false;
		text += len + 1;
	}
	return !*text;
}

/*
 * --list-words KIND prints the parser's own table of KIND, a line a word:
 * every word list, the colour names, the commands (rasterctl's own, then
 * the scene's); without KIND the kinds; an unknown KIND is status 2,
 * listing them.
 */
static void test_list_words(void)
{
	const char *names[200], *kinds[WORDS_COUNT + 2] = {"commands", "colors"};
	struct run r;
	char err[4096];
	uint32_t argb;
	size_t n;

	for (unsigned k = 0; k < WORDS_COUNT; k++) {
		const struct words *l = words_get((enum words_kind)k);

		kinds[k + 2] = l->kind;
		CHECK(run_options(&r, (const char *[]){"--list-words", l->kind}, 2, err,
				  sizeof(err)) == 0 &&
			      lines_are(r.printed, l->names, l->n),
		      "--list-words %s: %s", l->kind, r.printed);
	}
	for (n = 0; n < 200 && (names[n] = color_name(n, &argb)); n++)
		;
	CHECK(run_options(&r, (const char *[]){"--list-words", "colors"}, 2, err, sizeof(err)) == 0,
	      "--list-words colors");
	CHECK(!strncmp(r.printed, "aliceblue\nantiquewhite\n", 23) && n == 149, "colours: %.60s",
	      r.printed);
	names[0] = "info", names[1] = "run", names[2] = "snapshot", names[3] = "events";
	for (n = 4; n < 200 && (names[n] = scene_command_name(n - 4)); n++)
		;
	CHECK(run_options(&r, (const char *[]){"--list-words", "commands"}, 2, err,
			  sizeof(err)) == 0 &&
		      lines_are(r.printed, names, n),
	      "--list-words commands: %s", r.printed);
	CHECK(run_options(&r, (const char *[]){"--list-words"}, 1, err, sizeof(err)) == 0 &&
		      lines_are(r.printed, kinds, WORDS_COUNT + 2),
	      "--list-words: %s", r.printed);
	CHECK(run_options(&r, (const char *[]){"--list-words", "colours"}, 2, err, sizeof(err)) == 2 &&
		      strstr(err, "unknown kind 'colours'") && strstr(err, " hinting)"),
	      "--list-words colours: %s", err);
}

/* The buffer commands on the command line: accum's and freebuffers' names that are commands too. */
static void test_buffer_commands_become_requests(void)
{
	static const char *const args[] = {"stencil",
					   "notequal",
					   "3",
					   "0x0f",
					   "fail=zero",
					   "pass=invert",
					   "wmask=0x3c",
					   "clearstencil",
					   "7",
					   "mask",
					   "use",
					   "write",
					   "subtract",
					   "clearmask",
					   "200",
					   "colorwrite",
					   "off",
					   "accum",
					   "accum",
					   "0.25",
					   "motion",
					   "8",
					   "jitter",
					   "seed=5",
					   "pivot=1,2",
					   "to=3,4,90,2",
					   "0",
					   "0",
					   "10",
					   "0",
					   "0",
					   "10.1",
					   "flood",
					   "3,-4",
					   "boundary=0xff0000",
					   "8",
					   "tol=9",
					   "freebuffers",
					   "stencil",
					   "freebuffers",
					   "all"};
	const struct proto_set_stencil *st;
	const struct proto_motion *m;
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, sizeof(args) / sizeof(args[0])))
		return;
	welcome(&r);
	st = &q.u.set_stencil;
	CHECK(expect(&r, PROTO_SET_STENCIL, &q) && st->enable == 1 &&
		      st->func == PROTO_DEPTH_NOTEQUAL && st->ref == 3 && st->mask == 0x0f &&
		      st->op_fail == PROTO_STENCIL_ZERO && st->op_pass == PROTO_STENCIL_INVERT &&
		      st->write_mask == 0x3c,
	      "stencil");
	CHECK(expect(&r, PROTO_CLEAR_STENCIL, &q) && q.u.clear_stencil.value == 7, "clearstencil");
	CHECK(expect(&r, PROTO_SET_MASK, &q) && q.u.set_mask.use == 1 && q.u.set_mask.write == 1 &&
		      q.u.set_mask.op == PROTO_MASK_SUBTRACT,
	      "mask");
	CHECK(expect(&r, PROTO_CLEAR_MASK, &q) && q.u.clear_mask.value == 200, "clearmask");
	CHECK(expect(&r, PROTO_SET_COLOR_WRITE, &q) && q.u.set_color_write.enable == 0,
	      "colorwrite");
	CHECK(expect(&r, PROTO_ACCUM, &q) && q.u.accum.op == PROTO_ACCUM_ACCUM &&
		      q.u.accum.value == 0.25f,
	      "accum accum");
	m = &q.u.motion.m;
	CHECK(expect(&r, PROTO_MOTION, &q) && m->samples == 8 && m->time == PROTO_TIME_JITTER &&
		      m->seed == 5 && m->pivot_x == 1 && m->pivot_y == 2 && m->from.scale == 1 &&
		      m->from.angle == 0 && m->to.tx == 3 && m->to.ty == 4 && m->to.scale == 2 &&
		      fabs(m->to.angle - M_PI / 2) < 1e-15 && q.u.motion.poly.npoints == 3 &&
		      proto_request_f64(&q) &&
		      proto_points_get(q.u.motion.poly.pts, true, 2).y == 10.1,
	      "motion, its angle in radians, 10.1 as float64");
	CHECK(expect(&r, PROTO_FLOOD, &q) && q.u.flood.x == 3 && q.u.flood.y == -4 &&
		      q.u.flood.mode == PROTO_FLOOD_BOUNDARY && q.u.flood.boundary == 0xffff0000 &&
		      q.u.flood.connectivity == 8 && q.u.flood.tolerance == 9,
	      "flood");
	CHECK(expect(&r, PROTO_FREE_BUFFERS, &q) &&
		      q.u.free_buffers.buffers == PROTO_BUFFER_STENCIL,
	      "freebuffers stencil");
	CHECK(expect(&r, PROTO_FREE_BUFFERS, &q) && q.u.free_buffers.buffers == PROTO_BUFFER_ALL,
	      "freebuffers all");
	CHECK(expect(&r, PROTO_PRESENT, &q) && answer_sync(&r), "present, sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
}

/*
 * info from a daemon with buffers but without server-info (an older one):
 * the caps by name (an unknown bit in hex), no SERVER_INFO asked, a line
 * that says the version is unknown, and STATS' bytes, a line a kind.
 */
static void test_info_prints_stats(void)
{
	static const char *const args[] = {"info"};
	struct proto_welcome w = peer_welcome();
	struct proto_stats_data d = {.width = 320,
				     .height = 240,
				     .textures = 2,
				     .pixels = 614400,
				     .depth = 0,
				     .stencil = 76800,
				     .mask = 5,
				     .accum = 1228800,
				     .texture_bytes = 4096,
				     .total = 1923301,
				     .limit = 1u << 26};
	struct proto_request q;
	struct run r;
	char err[512];

	w.caps = PROTO_CAPS_LAYERS | PROTO_CAPS_BUFFERS | 1u << 12;
	if (!start(&r, args, 1))
		return;
	if (expect(&r, PROTO_HELLO, &q))
		peer_send(r.fd, PROTO_WELCOME, 0, &w, sizeof(w), NULL, 0);
	CHECK(expect(&r, PROTO_STATS, &q), "stats asked (and no SERVER_INFO)");
	d.token = q.u.stats.token;
	peer_send(r.fd, PROTO_STATS_DATA, 0, &d, sizeof(d), NULL, 0);
	CHECK(answer_sync(&r), "sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
	CHECK(strstr(r.printed, "caps      layers buffers 0x1000\n") &&
		      strstr(r.printed, "daemon    version unknown") &&
		      strstr(r.printed, "layer     320x240, 2 textures\n") &&
		      strstr(r.printed, "memory    depth 0 bytes\n") &&
		      strstr(r.printed, "memory    stencil 76800 bytes\n") &&
		      strstr(r.printed, "memory    mask 5 bytes\n") &&
		      strstr(r.printed, "memory    accum 1228800 bytes\n") &&
		      strstr(r.printed, "memory    textures 4096 bytes\n") &&
		      strstr(r.printed, "memory    total 1923301 of 67108864 bytes\n"),
	      "stdout: %s", r.printed);
}

/* Answer a SERVER_INFO under token with texts: version, backend, backends of these lengths. */
static void send_server_info(struct run *r, uint32_t token, const char *texts, uint32_t version,
			     uint32_t backend, uint32_t backends)
{
	struct proto_server_info_data d = {token, version, backend, backends};

	peer_send(r->fd, PROTO_SERVER_INFO_DATA, 0, &d, sizeof(d), texts,
		  (size_t)version + backend + backends);
}

/*
 * info from a daemon with server-info: SERVER_INFO asked with its request
 * number as token, and the daemon's words printed as they came.
 */
static void test_info_prints_server_info(void)
{
	static const char *const args[] = {"info"};
	struct proto_welcome w = peer_welcome();
	struct proto_request q;
	struct run r;
	char err[512];

	w.caps = PROTO_CAPS_LAYERS | PROTO_CAPS_SERVER_INFO;
	if (!start(&r, args, 1))
		return;
	if (expect(&r, PROTO_HELLO, &q))
		peer_send(r.fd, PROTO_WELCOME, 0, &w, sizeof(w), NULL, 0);
	CHECK(expect(&r, PROTO_SERVER_INFO, &q) && q.u.server_info.token == 2,
	      "SERVER_INFO asked as request 2");
	send_server_info(&r, q.u.server_info.token, "7.6.5~rc1fbdev:/dev/fb1mem fbdev", 9, 14, 9);
	CHECK(answer_sync(&r), "sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
	CHECK(strstr(r.printed, "caps      layers server-info\n") &&
		      strstr(r.printed, "daemon    rasterd 7.6.5~rc1\n") &&
		      strstr(r.printed, "backend   fbdev:/dev/fb1\n") &&
		      strstr(r.printed, "backends  mem fbdev\n") && !strstr(r.printed, "memory"),
	      "stdout: %s", r.printed);
}

/*
 * A daemon that answers SERVER_INFO with another token, or a NUL inside
 * a text, breaks the connection (exit 1, nothing of it printed); one
 * that refuses it is reported and info carries on.
 */
static void test_info_server_info_hostile(void)
{
	static const char *const args[] = {"info"};
	struct proto_welcome w = peer_welcome();
	struct proto_error_event e = {2, PROTO_ERR_STATE, 4};
	struct proto_request q;
	struct run r;
	char err[512];

	w.caps = PROTO_CAPS_LAYERS | PROTO_CAPS_SERVER_INFO;
	for (int k = 0; k < 3; k++) {
		if (!start(&r, args, 1))
			return;
		if (expect(&r, PROTO_HELLO, &q))
			peer_send(r.fd, PROTO_WELCOME, 0, &w, sizeof(w), NULL, 0);
		CHECK(expect(&r, PROTO_SERVER_INFO, &q), "SERVER_INFO asked");
		if (k == 0)
			send_server_info(&r, q.u.server_info.token + 1, "1memmem", 1, 3, 3);
		else if (k == 1)
			send_server_info(&r, q.u.server_info.token, "1m\0mmem", 1, 3, 3);
		else
			peer_send(r.fd, PROTO_ERROR, 0, &e, sizeof(e), "nope", 4);
		if (k == 2)
			CHECK(answer_sync(&r), "sync after a refusal");
		CHECK(finish(&r, err, sizeof(err)) == 1, "case %d: exit 1; stderr: %s", k, err);
		CHECK(!strstr(r.printed, "daemon    rasterd"), "case %d printed: %s", k,
		      r.printed);
		CHECK(k < 2 || strstr(err, "server info refused"), "refusal: %s", err);
	}
}

/* This process's own file name for name, in /tmp (two suites may run side by side). */
static const char *tmp_path(const char *name)
{
	static char path[8][96];
	static int k;
	char *p = path[k++ % 8];

	snprintf(p, sizeof(path[0]), "/tmp/rd-ctl-%d-%s", (int)getpid(), name);
	return p;
}

/* w x h pixels 0xAARRGGBB of the test's own, straight alpha. */
static uint32_t *pixels(uint32_t w, uint32_t h, uint32_t seed)
{
	uint32_t *px = malloc((size_t)w * h * 4);

	for (size_t i = 0; px && i < (size_t)w * h; i++)
		px[i] = (uint32_t)((i + seed) * 2654435761u) ^ (uint32_t)(i >> 3);
	return px;
}

/* px as an 8-bit RGBA PNG written by libpng (its simplified API) at path. */
static bool write_png(const char *path, const uint32_t *px, uint32_t w, uint32_t h)
{
	png_image img = {.version = PNG_IMAGE_VERSION, .width = w, .height = h,
			 .format = PNG_FORMAT_BGRA};

	/* BGRA bytes are the little-endian 0xAARRGGBB of the wire */
	return px && png_image_write_to_file(&img, path, 0, px, (png_int_32)w * 4, NULL);
}

/* The TEXTURE_DATA bands of texture id, w x h ARGB8888, read and compared with px. */
static bool texels_arrive(struct run *r, uint32_t id, const uint32_t *px, uint32_t w, uint32_t h)
{
	struct proto_request q;
	uint32_t row = 0;

	while (row < h) {
		const struct proto_texture_rect *t = &q.u.texture_data.r;

		if (!expect(r, PROTO_TEXTURE_DATA, &q) || t->id != id ||
		    t->format != PROTO_TEXEL_ARGB8888 || t->x != 0 || t->w != w || t->y != row ||
		    memcmp(q.u.texture_data.texels, px + (size_t)row * w, (size_t)t->w * t->h * 4))
			return false;
		row += t->h;
	}
	return true;
}

/* An IMAGE of id with filter into the rectangle x, y, w, h: its corners clockwise. */
static bool image_arrives(struct run *r, uint32_t id, uint32_t filter, double x, double y,
			  double w, double h)
{
	const double want[8] = {x, y, x + w, y, x + w, y + h, x, y + h};
	struct proto_request q;

	if (!expect(r, PROTO_IMAGE, &q) || q.u.image.i.id != id || q.u.image.i.filter != filter)
		return false;
	for (int i = 0; i < 4; i++)
		if (q.u.image.q[i].x != want[2 * i] || q.u.image.q[i].y != want[2 * i + 1])
			return false;
	return true;
}

static bool freed(struct run *r, uint32_t id)
{
	struct proto_request q;

	return expect(r, PROTO_FREE_TEXTURE, &q) && q.u.free_texture.id == id;
}

/* A small PNG goes through the socket, is drawn at its size with bilinear, and is freed. */
static void test_image_small_inline(void)
{
	const uint32_t w = 5, h = 3;
	uint32_t *px = pixels(w, h, 1);
	const char *png = tmp_path("small.png");
	const char *const args[] = {"image", png, "3", "4.5"};
	struct proto_request q;
	struct run r;
	char err[512];

	CHECK(write_png(png, px, w, h), "write %s", png);
	CHECK(start(&r, args, 4), "connects");
	welcome(&r);
	CHECK(expect(&r, PROTO_TEXTURE, &q) && q.u.texture.id == 0xffffffffu &&
		      q.u.texture.width == w && q.u.texture.height == h &&
		      q.u.texture.format == PROTO_TEXEL_ARGB8888,
	      "TEXTURE");
	CHECK(texels_arrive(&r, 0xffffffffu, px, w, h), "the file's pixels as texels");
	CHECK(image_arrives(&r, 0xffffffffu, PROTO_FILTER_BILINEAR, 3, 4.5, w, h),
	      "IMAGE at its own size");
	CHECK(freed(&r, 0xffffffffu), "FREE_TEXTURE");
	CHECK(expect(&r, PROTO_PRESENT, &q) && answer_sync(&r), "present, sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
	unlink(png);
	free(px);
}

/*
 * A PNG of more than 256 KiB goes in a memfd sealed against shrinking,
 * growing and writing, holding exactly its pixels, passed once.
 */
static void test_image_large_in_a_sealed_memfd(void)
{
	static uint32_t buf[64];
	const uint32_t w = 300, h = 250;
	uint32_t *px = pixels(w, h, 2);
	const char *png = tmp_path("large.png");
	const char *const args[] = {"image", png, "0", "-1", "10", "20.25", "--filter", "nearest"};
	const struct proto_texture_memfd *m;
	struct peer_fds fds = {0};
	struct proto_request q;
	struct stat st = {0};
	struct run r;
	void *map = MAP_FAILED;
	char err[512];
	int seals = -1;

	CHECK(write_png(png, px, w, h) && (size_t)w * h * 4 > 256 * 1024, "write %s", png);
	CHECK(start(&r, args, 8), "connects");
	welcome(&r);
	m = &q.u.texture_memfd;
	CHECK(peer_read_fds(r.fd, buf, sizeof(buf), &q, &fds) == PROTO_ERR_NONE &&
		      q.opcode == PROTO_TEXTURE_MEMFD && m->id == 0xffffffffu && m->width == w &&
		      m->height == h && m->format == PROTO_TEXEL_ARGB8888 && m->stride == w * 4 &&
		      m->offset == 0,
	      "TEXTURE_MEMFD");
	CHECK(fds.n == 1 && fds.with_header == 1, "%d descriptors", fds.n);
	if (fds.n == 1) {
		seals = fcntl(fds.v[0], F_GET_SEALS);
		fstat(fds.v[0], &st);
		map = mmap(NULL, (size_t)w * h * 4, PROT_READ, MAP_SHARED, fds.v[0], 0);
	}
	CHECK(seals >= 0 && (seals & (F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE)) ==
				    (F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE),
	      "seals %#x", seals);
	CHECK(st.st_size == (off_t)w * h * 4, "%lld bytes", (long long)st.st_size);
	CHECK(map != MAP_FAILED && !memcmp(map, px, (size_t)w * h * 4), "the memfd holds the pixels");
	CHECK(image_arrives(&r, 0xffffffffu, PROTO_FILTER_NEAREST, 0, -1, 10, 20.25),
	      "IMAGE into the rectangle, nearest");
	CHECK(freed(&r, 0xffffffffu), "FREE_TEXTURE");
	CHECK(expect(&r, PROTO_PRESENT, &q) && answer_sync(&r), "present, sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
	if (map != MAP_FAILED)
		munmap(map, (size_t)w * h * 4);
	for (int i = 0; i < fds.n && i < PEER_MAX_FDS; i++)
		close(fds.v[i]);
	unlink(png);
	free(px);
}

/* rasterctl with args: never connecting, exit 1, stderr naming file and saying reason. */
static void check_unreadable(const char *const *args, size_t n, const char *file,
			     const char *reason)
{
	struct run r;
	char err[512];

	CHECK(!start(&r, args, n), "%s: never connects", file);
	CHECK(finish(&r, err, sizeof(err)) == 1, "%s: exit 1", file);
	CHECK(strstr(err, file) && strstr(err, reason), "%s: stderr: %s", file, err);
}

/*
 * A missing, truncated or non-PNG file is named with the reason, exit 1,
 * before connecting; after other drawing, nothing more is sent and nothing
 * presented.
 */
static void test_unreadable_png_stops_before_drawing(void)
{
	uint32_t *px = pixels(40, 30, 3);
	const char *good = tmp_path("good.png"), *cut = tmp_path("cut.png");
	const char *text = tmp_path("text.png"), *missing = tmp_path("missing.png");
	const char *const a1[] = {"image", missing, "0", "0"};
	const char *const a2[] = {"image", cut, "0", "0"};
	const char *const a3[] = {"image", text, "0", "0"};
	const char *scene = tmp_path("cut.scene");
	const char *const a4[] = {"run", scene};
	const char *const a5[] = {"clear", "0xff0000", "image", cut, "0", "0", "rect", "0", "0", "1", "1"};
	struct proto_request q;
	struct stat st;
	struct run r;
	char err[512];
	FILE *f;

	CHECK(write_png(good, px, 40, 30) && stat(good, &st) == 0 && truncate(good, 0) == 0,
	      "setup");
	CHECK(write_png(cut, px, 40, 30) && truncate(cut, st.st_size / 2) == 0, "cut");
	f = fopen(text, "w");
	CHECK(f && fputs("P3 not a PNG but a PPM header\n", f) >= 0 && !fclose(f), "text");
	unlink(missing);
	check_unreadable(a1, 4, missing, "No such file or directory");
	check_unreadable(a2, 4, cut, "truncated");
	check_unreadable(a3, 4, text, "Not a PNG file");
	f = fopen(scene, "w");
	CHECK(f && fprintf(f, "clear 0xff000000\ntexture 3 %s\nrect 0 0 1 1\n", cut) > 0 &&
		      !fclose(f),
	      "scene");
	CHECK(start(&r, a4, 2), "connects for the scene's clear");
	welcome(&r);
	CHECK(expect(&r, PROTO_CLEAR, &q), "clear");
	CHECK(answer_sync(&r), "then only the final sync: the run stops at the texture");
	CHECK(finish(&r, err, sizeof(err)) == 1, "exit 1");
	CHECK(strstr(err, ":2: ") && strstr(err, cut) && strstr(err, "truncated"), "stderr: %s",
	      err);
	CHECK(start(&r, a5, 11), "connects for the clear");
	welcome(&r);
	CHECK(expect(&r, PROTO_CLEAR, &q), "clear");
	CHECK(answer_sync(&r), "then only the final sync: no texture, no rect, no present");
	CHECK(finish(&r, err, sizeof(err)) == 1, "exit 1");
	CHECK(strstr(err, cut) && strstr(err, "not a valid PNG") && strstr(err, "truncated"),
	      "stderr: %s", err);
	unlink(good);
	unlink(cut);
	unlink(text);
	unlink(scene);
	free(px);
}

/* blend, texture, texture-use, a mesh with uv, texture-free: their requests, in order. */
static void test_texture_commands_and_blend(void)
{
	const uint32_t w = 4, h = 4;
	uint32_t *px = pixels(w, h, 4);
	const char *png = tmp_path("tex.png");
	const char *const args[] = {"blend", "multiply", "texture", "7", png, "texture-use", "7",
				    "nearest", "repeat", "mirror", "mesh", "list", "0,0@0,0",
				    "10,0@1.5,0", "0,10@0,-0.25", "texture-free", "7", "blend",
				    "src-over"};
	struct proto_request q;
	struct run r;
	char err[512];

	CHECK(write_png(png, px, w, h), "write %s", png);
	CHECK(start(&r, args, sizeof(args) / sizeof(args[0])), "connects");
	welcome(&r);
	CHECK(expect(&r, PROTO_SET_BLEND, &q) && q.u.set_blend.op == PROTO_BLEND_MULTIPLY, "blend");
	CHECK(expect(&r, PROTO_TEXTURE, &q) && q.u.texture.id == 7 && q.u.texture.width == w,
	      "texture 7");
	CHECK(texels_arrive(&r, 7, px, w, h), "its texels");
	CHECK(expect(&r, PROTO_SET_TEXTURE, &q) && q.u.set_texture.id == 7 &&
		      q.u.set_texture.filter == PROTO_FILTER_NEAREST &&
		      q.u.set_texture.wrap_u == PROTO_WRAP_REPEAT &&
		      q.u.set_texture.wrap_v == PROTO_WRAP_MIRROR,
	      "texture-use");
	CHECK(expect(&r, PROTO_MESH, &q) && q.u.mesh.m.attrs == PROTO_VERTEX_UV &&
		      q.u.mesh.m.nvertices == 3 && proto_vertex_get(&q, 1).u == 1.5 &&
		      proto_vertex_get(&q, 2).v == -0.25 && proto_vertex_get(&q, 1).x == 10,
	      "a mesh with uv");
	CHECK(freed(&r, 7), "texture-free");
	CHECK(expect(&r, PROTO_SET_BLEND, &q) && q.u.set_blend.op == PROTO_BLEND_SRC_OVER, "blend");
	CHECK(expect(&r, PROTO_PRESENT, &q) && answer_sync(&r), "present, sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
	unlink(png);
	free(px);
}

/* A refusal of any of an image's requests (here its TEXTURE) names the image's argument. */
static void test_refused_texture_names_the_image(void)
{
	uint32_t *px = pixels(6, 2, 5);
	const char *png = tmp_path("refused.png");
	const char *const args[] = {"color", "0xffffffff", "image", png, "1", "1"};
	struct proto_error_event e = {3, PROTO_ERR_NO_MEMORY, 9};
	struct proto_request q;
	struct run r;
	char err[512];

	CHECK(write_png(png, px, 6, 2), "write %s", png);
	CHECK(start(&r, args, 6), "connects");
	welcome(&r);
	CHECK(expect(&r, PROTO_SET_COLOR, &q) && expect(&r, PROTO_TEXTURE, &q) &&
		      texels_arrive(&r, 0xffffffffu, px, 6, 2) &&
		      image_arrives(&r, 0xffffffffu, PROTO_FILTER_BILINEAR, 1, 1, 6, 2) &&
		      freed(&r, 0xffffffffu) && expect(&r, PROTO_PRESENT, &q),
	      "the image's requests");
	peer_send(r.fd, PROTO_ERROR, 0, &e, sizeof(e), "no memory", 9);
	CHECK(answer_sync(&r), "sync");
	CHECK(finish(&r, err, sizeof(err)) == 1, "exit 1");
	CHECK(strstr(err, "argument 5") && strstr(err, "no memory"), "stderr: %s", err);
	unlink(png);
	free(px);
}

/*
 * font --data, text with its options, font-close and text in the font
 * last opened: a sealed memfd of the file's bytes, TEXT with the values
 * (a quarter turn exact), the string that names a command drawn as text.
 */
static void test_text_commands_become_requests(void)
{
	static uint32_t buf[1024];
	static const char bytes[] = "not really a font, but bytes to pass";
	const char *ttf = tmp_path("font.ttf");
	const char *const args[] = {"font", "1", "--data", ttf, "text", "5", "6.5", "clear",
				    "size=20", "rotate=90", "font=1", "language=ar", "font-close",
				    "1", "text", "0", "0", "x"};
	const struct proto_text *t;
	struct peer_fds fds = {0};
	struct proto_request q;
	struct run r;
	char err[512], got[64] = {0};
	int seals = -1, fd = open(ttf, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);

	CHECK(fd >= 0 && write(fd, bytes, sizeof(bytes)) == (ssize_t)sizeof(bytes), "write %s",
	      ttf);
	if (fd >= 0)
		close(fd);
	CHECK(start(&r, args, sizeof(args) / sizeof(args[0])), "connects");
	welcome(&r);
	CHECK(peer_read_fds(r.fd, buf, sizeof(buf), &q, &fds) == PROTO_ERR_NONE &&
		      q.opcode == PROTO_FONT_MEMFD && q.u.font_memfd.id == 1 &&
		      q.u.font_memfd.offset == 0 && q.u.font_memfd.length == sizeof(bytes),
	      "FONT_MEMFD of the file's length");
	CHECK(fds.n == 1, "%d descriptors", fds.n);
	if (fds.n == 1) {
		seals = fcntl(fds.v[0], F_GET_SEALS);
		CHECK(pread(fds.v[0], got, sizeof(got), 0) == (ssize_t)sizeof(bytes) &&
			      !memcmp(got, bytes, sizeof(bytes)),
		      "the memfd holds the file");
	}
	CHECK(seals >= 0 && (seals & (F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE)) ==
				    (F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE),
	      "seals %#x", seals);
	t = &q.u.text.t;
	CHECK(expect(&r, PROTO_TEXT, &q) && t->font == 1 && t->fallback == 0 && t->size == 20 &&
		      t->x == 5 && t->y == 6.5 && t->m[0] == 0 && t->m[1] == -1 && t->m[2] == 1 &&
		      t->m[3] == 0 && !strcmp(t->language, "ar") && t->len == 5 &&
		      !memcmp(q.u.text.utf8, "clear", 5),
	      "TEXT of \"clear\", a quarter turn exact, language ar");
	CHECK(expect(&r, PROTO_FONT_CLOSE, &q) && q.u.font_close.id == 1, "FONT_CLOSE");
	CHECK(expect(&r, PROTO_TEXT, &q) && t->font == 1 && t->size == 16 && t->m[0] == 1 &&
		      t->align == PROTO_ALIGN_START && t->len == 1,
	      "TEXT in the font last opened, the defaults");
	CHECK(expect(&r, PROTO_PRESENT, &q) && answer_sync(&r), "present, sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
	for (int i = 0; i < fds.n && i < PEER_MAX_FDS; i++)
		close(fds.v[i]);
	unlink(ttf);
}

/* Before any font, the daemon's sans-serif as font 4294967295; measure prints its answer. */
static void test_measure_prints_the_extents(void)
{
	static const char *const args[] = {"measure", "1", "2", "Hi", "align=end"};
	struct proto_text_extents e = {0, 2, 10.5, -0.25, 1, -12, 9.25, 3, 14, 4.125, 0.1};
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, sizeof(args) / sizeof(args[0])))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_FONT_OPEN, &q) && q.u.font_open.f.id == 0xffffffffu &&
		      q.u.font_open.f.kind == PROTO_FONT_PATTERN && q.u.font_open.f.len == 10 &&
		      !memcmp(q.u.font_open.name, "sans-serif", 10),
	      "FONT_OPEN of sans-serif");
	CHECK(expect(&r, PROTO_TEXT_MEASURE, &q) && q.u.text.t.font == 0xffffffffu &&
		      q.u.text.t.token == 3 && q.u.text.t.align == PROTO_ALIGN_END,
	      "TEXT_MEASURE, its token its number");
	e.token = q.u.text.t.token;
	peer_send(r.fd, PROTO_TEXT_EXTENTS, 0, &e, sizeof(e), NULL, 0);
	CHECK(answer_sync(&r), "sync, with no present: nothing drawn");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
	CHECK(!strcmp(r.printed, "advance 10.5 -0.25 ink 1 -12 9.25 3 ascent 14 descent 4.125 "
				 "gap 0.1 glyphs 2\n"),
	      "stdout: %s", r.printed);
}

/* A refused measure is reported at once, naming its argument; rasterctl carries on. */
static void test_measure_refused(void)
{
	static const char *const args[] = {"font", "2", "/no/such.ttf", "measure", "1", "2",
					   "x", "font=2", "rect", "0", "0", "1", "1"};
	struct proto_error_event e = {3, PROTO_ERR_STATE, 13};
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, sizeof(args) / sizeof(args[0])))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_FONT_OPEN, &q) && q.u.font_open.f.kind == PROTO_FONT_FILE &&
		      !memcmp(q.u.font_open.name, "/no/such.ttf", 12),
	      "FONT_OPEN of the path");
	CHECK(expect(&r, PROTO_TEXT_MEASURE, &q) && q.u.text.t.font == 2, "TEXT_MEASURE");
	peer_send(r.fd, PROTO_ERROR, 0, &e, sizeof(e), "font not open", 13);
	CHECK(expect(&r, PROTO_RECT, &q), "the run carries on");
	CHECK(expect(&r, PROTO_PRESENT, &q) && answer_sync(&r), "present, sync");
	CHECK(finish(&r, err, sizeof(err)) == 1, "exit 1");
	CHECK(strstr(err, "argument 6: measure refused") && strstr(err, "font not open") &&
		      !r.printed[0],
	      "stderr: %s, stdout: %s", err, r.printed);
}

/*
 * A relative font path is made absolute (the daemon's working directory
 * is not rasterctl's); one that names nothing stops the run before any
 * request of it, with status 1 and the path named.
 */
static void test_font_paths_made_absolute(void)
{
	static const char *const args[] = {"font", "3", ".", "font", "4", "no-such-font.ttf",
					   "rect", "0", "0", "1", "1"};
	char cwd[512], err[512];
	struct proto_request q;
	struct run r;

	CHECK(getcwd(cwd, sizeof(cwd)), "cwd");
	if (!start(&r, args, sizeof(args) / sizeof(args[0])))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_FONT_OPEN, &q) && q.u.font_open.f.id == 3 &&
		      q.u.font_open.f.kind == PROTO_FONT_FILE &&
		      q.u.font_open.f.len == strlen(cwd) &&
		      !memcmp(q.u.font_open.name, cwd, strlen(cwd)),
	      "'.' sent as %s", cwd);
	CHECK(answer_sync(&r), "then only the sync: no FONT_OPEN of 4, no RECT, no PRESENT");
	CHECK(finish(&r, err, sizeof(err)) == 1, "exit 1");
	CHECK(strstr(err, "no-such-font.ttf: No such file"), "stderr: %s", err);
}

static void test_panel_commands_become_requests(void)
{
	static const char *const args[] = {"blank", "unblank", "brightness", "0x40", "brightness",
					   "0"};
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, 6))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_BLANK, &q) && q.u.blank.blank == 1, "blank");
	CHECK(expect(&r, PROTO_BLANK, &q) && q.u.blank.blank == 0, "unblank");
	CHECK(expect(&r, PROTO_SET_BRIGHTNESS, &q) && q.u.set_brightness.percent == 64, "0x40");
	CHECK(expect(&r, PROTO_SET_BRIGHTNESS, &q) && q.u.set_brightness.percent == 0, "0");
	CHECK(answer_sync(&r), "a final sync, no present");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
}

/*
 * events 5: the subscription to both kinds, confirmed by a sync, then the
 * events of one write, inputs and powers interleaved, printed in the order
 * they came; a sixth is not printed.
 */
static void test_events_prints_lines_in_order(void)
{
	static const char *const args[] = {"events", "5"};
	const struct proto_input in[3] = {
		{0, 1, 12345678, "ok"}, {0, 0, 22345678, "ok"}, {7, 1, 1, "back_2-x"}};
	const struct proto_power pw[3] = {{1, 40, PROTO_POWER_IDLE, 0},
					  {0, PROTO_BRIGHTNESS_NONE, PROTO_POWER_WAKE, 0},
					  {0, 100, PROTO_POWER_REQUEST, 0}};
	uint8_t buf[6 * 40];
	size_t len = 0;
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, 2))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_SUBSCRIBE, &q) && q.u.subscribe.events == PROTO_SUBSCRIBE_ALL,
	      "subscribe to both");
	CHECK(answer_sync(&r), "the subscription's sync");
	len += proto_encode(buf + len, sizeof(buf) - len, PROTO_INPUT, 0, &in[0], 32, NULL, 0);
	len += proto_encode(buf + len, sizeof(buf) - len, PROTO_POWER, 0, &pw[0], 16, NULL, 0);
	len += proto_encode(buf + len, sizeof(buf) - len, PROTO_INPUT, 0, &in[1], 32, NULL, 0);
	len += proto_encode(buf + len, sizeof(buf) - len, PROTO_POWER, 0, &pw[1], 16, NULL, 0);
	len += proto_encode(buf + len, sizeof(buf) - len, PROTO_INPUT, 0, &in[2], 32, NULL, 0);
	len += proto_encode(buf + len, sizeof(buf) - len, PROTO_POWER, 0, &pw[2], 16, NULL, 0);
	CHECK(write(r.fd, buf, len) == (ssize_t)len, "events written");
	CHECK(answer_sync(&r), "the final sync");
	CHECK(finish(&r, err, sizeof(err)) == 0, "exit 0; stderr: %s", err);
	CHECK(!strcmp(r.printed, "input 0 ok pressed 12345678\n"
				 "power blanked=1 brightness=40 reason=idle\n"
				 "input 0 ok released 22345678\n"
				 "power blanked=0 brightness=none reason=wake\n"
				 "input 7 back_2-x pressed 1\n"),
	      "printed:\n%s", r.printed);
}

/* A daemon without the panel refuses the subscription: reported, exit 1. */
static void test_events_refused(void)
{
	static const char *const args[] = {"events"};
	struct proto_error_event e = {2, PROTO_ERR_BAD_OPCODE, 12};
	struct proto_request q;
	struct run r;
	char err[512];

	if (!start(&r, args, 1))
		return;
	welcome(&r);
	CHECK(expect(&r, PROTO_SUBSCRIBE, &q), "subscribe");
	peer_send(r.fd, PROTO_ERROR, 0, &e, sizeof(e), "not handled", 12);
	CHECK(answer_sync(&r), "the subscription's sync");
	CHECK(answer_sync(&r), "the final sync");
	CHECK(finish(&r, err, sizeof(err)) == 1, "exit status; stderr: %s", err);
	CHECK(strstr(err, "events: refused") && strstr(err, "not handled") && !r.printed[0],
	      "stderr: %s, stdout: %s", err, r.printed);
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
	RUN(test_options);
	RUN(test_list_words);
	RUN(test_buffer_commands_become_requests);
	RUN(test_info_prints_stats);
	RUN(test_info_prints_server_info);
	RUN(test_info_server_info_hostile);
	RUN(test_image_small_inline);
	RUN(test_image_large_in_a_sealed_memfd);
	RUN(test_unreadable_png_stops_before_drawing);
	RUN(test_texture_commands_and_blend);
	RUN(test_refused_texture_names_the_image);
	RUN(test_text_commands_become_requests);
	RUN(test_measure_prints_the_extents);
	RUN(test_measure_refused);
	RUN(test_font_paths_made_absolute);
	RUN(test_panel_commands_become_requests);
	RUN(test_events_prints_lines_in_order);
	RUN(test_events_refused);
	return check_done();
}
