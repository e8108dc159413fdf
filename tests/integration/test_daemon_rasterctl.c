/* SPDX-License-Identifier: MIT */
/*
 * rasterctl (RASTERCTL_BIN) against the real daemon, found through
 * $RASTERD_SOCKET, checked on the front page: a scene file using every
 * command of client/rasterctl/SCENE.md shows what the same calls through librasterd
 * show on a second daemon, pixel for pixel, and so does one with coordinates
 * float32 cannot hold against the double calls; scenes piped in frame after
 * frame and the one-shot commands match the oracle; `snapshot` writes a PNG
 * of the front page; a line that does not parse stops the run there, and a
 * refused request is named by its line while the rest is drawn. `image` of
 * a PNG written here by libpng shows exactly its pixels, small (through
 * the socket) and large (in a memfd); a scene of textures, textured meshes
 * and blend operators shows what the same calls show; an unreadable PNG
 * exits 1 naming it, and nothing is shown. A star made the stencil in a
 * scene file clips what follows as the raster library's own stencil does,
 * and `info` shows the stencil's bytes, none before its first use.
 *
 * rasterctl's layer lives as long as its connection, so each run ends with
 * `run -` on a pipe that is held open until the front page has been read.
 */
#include <fcntl.h>
#include <math.h>
#include <png.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "harness.h"
#include "oracle.h"
#include "raster.h"
#include "rasterd.h"

#define W 160
#define H 120

static struct daemon d;	  /* the one rasterctl draws on */
static struct daemon ref; /* the same drawing through librasterd */
static char dir[64];	  /* scene files and snapshots */

/* A running rasterctl: its standard input and error. */
struct ctl {
	pid_t pid;
	int in, err;
};

/* Start rasterctl with args (NULL-terminated) on d's socket: true on success. */
static bool ctl_start(struct ctl *r, const char *const *args)
{
	const char *argv[64] = {"rasterctl"};
	int in[2], err[2];

	for (int i = 0; args[i] && i < 62; i++)
		argv[i + 1] = args[i];
	if (pipe(in) || pipe(err))
		return false;
	r->pid = fork();
	if (r->pid == 0) {
		dup2(in[0], 0);
		dup2(err[1], 2);
		close(in[1]);
		close(err[0]);
		setenv("RASTERD_SOCKET", d.socket, 1);
		execv(RASTERCTL_BIN, (char *const *)argv);
		_exit(127);
	}
	close(in[0]);
	close(err[1]);
	r->in = in[1];
	r->err = err[0];
	return r->pid > 0;
}

static bool ctl_write(struct ctl *r, const char *text)
{
	size_t len = strlen(text);

	return write(r->in, text, len) == (ssize_t)len;
}

/* End its input, wait: the exit status (-1 if it did not exit), stderr in buf. */
static int ctl_finish(struct ctl *r, char *buf, size_t cap)
{
	int status = -1;
	size_t len = 0;
	ssize_t n;

	close(r->in);
	while (len + 1 < cap && (n = read(r->err, buf + len, cap - 1 - len)) > 0)
		len += (size_t)n;
	buf[len] = '\0';
	close(r->err);
	waitpid(r->pid, &status, 0);
	return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* Run rasterctl with args and no input to the end: its exit status, stderr in buf. */
static int ctl_run(const char *const *args, char *buf, size_t cap)
{
	struct ctl r;

	if (!ctl_start(&r, args))
		return -1;
	return ctl_finish(&r, buf, cap);
}

static const char *write_file(const char *name, const char *text)
{
	static char path[2][128];
	static int k;
	char *p = path[k++ % 2];
	FILE *f;

	snprintf(p, sizeof(path[0]), "%s/%s", dir, name);
	f = fopen(p, "w");
	if (!f)
		return p;
	fputs(text, f);
	fclose(f);
	return p;
}

/* Read dm's front page until good(f, arg) holds or time is up: whether it did. */
static bool front_wait(const struct daemon *dm, struct front *f,
		       bool (*good)(const struct front *f, const void *arg), const void *arg)
{
	for (int i = 0; i < HARNESS_TIMEOUT_MS / 5; i++) {
		if (front_read(dm, f) == 0 && good(f, arg))
			return true;
		front_free(f);
		usleep(5000);
	}
	return front_read(dm, f) == 0 && good(f, arg);
}

static bool is_uniform(const struct front *f, const void *arg)
{
	uint32_t xrgb = *(const uint32_t *)arg;

	for (int i = 0; i < W * H; i++) {
		if (f->xrgb[i] != xrgb)
			return false;
	}
	return true;
}

static bool is_past(const struct front *f, const void *arg)
{
	return f->frame >= *(const uint64_t *)arg;
}

static bool same_as(const struct front *f, const void *arg)
{
	return !memcmp(f->xrgb, ((const struct front *)arg)->xrgb, (size_t)W * H * 4);
}

/*
 * Once rasterctl has gone its layer goes: the display turns black. The
 * frame count then, once no frame has come for a while (SETTLE_MS, ten
 * times that under a wrapper such as valgrind), so that a late frame of
 * the layer going away is not counted against the next run.
 */
#define SETTLE_MS 300
static uint64_t settled_black(void)
{
	static const uint32_t black = 0;
	int quiet_ms = getenv("RASTERD_WRAPPER") ? 10 * SETTLE_MS : SETTLE_MS;
	struct front f;
	bool ok = front_wait(&d, &f, is_uniform, &black);
	uint64_t frame = f.frame;

	CHECK(ok, "the display did not return to black after rasterctl exited");
	front_free(&f);
	for (int still = 0; ok && still < quiet_ms; still += 50) {
		usleep(50 * 1000);
		if (front_read(&d, &f) != 0)
			break;
		if (f.frame != frame)
			still = -50;
		frame = f.frame;
		front_free(&f);
	}
	return frame;
}

/* Compare two front pages; report the first difference. */
static void check_same(const struct front *a, const struct front *b, const char *what)
{
	int bad = 0;

	for (int i = 0; a->xrgb && b->xrgb && i < W * H; i++) {
		if (a->xrgb[i] != b->xrgb[i] && bad++ == 0)
			CHECK(0, "%s: pixel (%d, %d) is 0x%06x, expected 0x%06x", what, i % W, i / W,
			      a->xrgb[i], b->xrgb[i]);
	}
	CHECK(a->xrgb && b->xrgb && bad == 0, "%s: %d pixels differ", what, bad);
}

/* Present c's drawing on ref and read ref's front page once it is shown. */
static bool ref_show(struct rd_conn *c, struct front *f)
{
	int64_t frame = rd_present(c);

	memset(f, 0, sizeof(*f));
	return frame > 0 && rd_wait_presented(c, (uint32_t)frame, HARNESS_TIMEOUT_MS) == 0 &&
	       rd_sync(c, NULL) == 0 && front_read(&ref, f) == 0;
}

/* Run rasterctl with args until d shows want, pixel for pixel; it must succeed silently. */
static void check_shows(const char *const *args, const struct front *want, const char *what)
{
	struct front got = {0};
	struct ctl r;
	char err[512];

	CHECK(ctl_start(&r, args), "%s: start rasterctl", what);
	CHECK(want->xrgb && front_wait(&d, &got, same_as, want),
	      "%s: the frame never equalled the calls'", what);
	check_same(&got, want, what);
	CHECK(ctl_finish(&r, err, sizeof(err)) == 0 && !*err, "%s: rasterctl failed: %s", what,
	      err);
	settled_black();
	front_free(&got);
}

/* Every command and argument form of SCENE.md, comments and blank lines. */
static const char every_command[] =
	"# every command of SCENE.md\n"
	"layer 8 6 140 100 2 visible\n"
	"\n"
	"clear 0x101820\n"
	"color 0xffe0a040   # a comment after a command\n"
	"fill-rule even-odd\n"
	"polygon 10.5 8.25 130 20 40.5 95 | 60 30 100 35 80 70\n"
	"fill-rule nonzero\n"
	"color 0xc04080ff\n"
	"poly 100 5 120 60 75 25 130 25 85 60\n"
	"stroke 7.5 round round\n"
	"color 0x60e080\n"
	"polyline 15 90 50 55.5 85.25 90 120 60\n"
	"stroke 5 square bevel\n"
	"polyline closed 20 20 60 15 50 50\n"
	"stroke 6 butt miter 1.5\n"
	"polyline 70 80 100 70 72 60\n"
	"stroke 1\n"
	"color 0xffffffff\n"
	"line 3.5 95.2 137.1 2.25\n"
	"aa none\n"
	"line 2 3 130 60\n"
	"polygon 90 40 110 45 95 58\n"
	"aa grid4\n"
	"clip 60 40 50 30\n"
	"color 0x80ff2020\n"
	"rect 40.6 20.2 50.5 40.3\n"
	"clip reset\n"
	"aa jitter 7\n"
	"polygon 5 60 30 62 18 80\n"
	"aa stochastic 0x2a\n"
	"polygon 110 70 135 72 120 95\n"
	"aa grid2\n"
	"polygon 40 60 55 62 45 75\n"
	"aa grid8\n"
	"polygon 60 85 75 87 65 99\n"
	"aa grid16\n"
	"polygon 85 85 100 87 90 99\n"
	"aa adaptive\n"
	"polygon 120 5 138 8 125 20\n"
	"aa exact\n"
	"color 0x9000ff80\n"
	"segments 5 5 60 40 10 50 70 10\n"
	"polygons 20 30 60 30 40 70 | 30 40 70 40 50 80\n"
	"present\n"
	"sync\n"
	"layer 8 6 140 100 -1 hidden\n"
	"layer 12 4 140 100 3\n"
	"color 0x8000ffff\n"
	"rect 0 0 20.5 20.5\n"
	"present\n";

static void draw_every_command(struct rd_conn *c)
{
	static const struct rd_point two[] = {{10.5f, 8.25f}, {130, 20}, {40.5f, 95},
					       {60, 30},      {100, 35}, {80, 70}};
	static const uint32_t two_counts[] = {3, 3};
	static const struct rd_point star[] = {{100, 5}, {120, 60}, {75, 25}, {130, 25}, {85, 60}};
	static const struct rd_point zig[] = {{15, 90}, {50, 55.5f}, {85.25f, 90}, {120, 60}};
	static const struct rd_point tri[] = {{20, 20}, {60, 15}, {50, 50}};
	static const struct rd_point hook[] = {{70, 80}, {100, 70}, {72, 60}};
	static const struct {
		enum rd_aa aa;
		uint32_t seed;
		struct rd_point p[3];
	} small[] = {
		{RD_AA_JITTER, 7, {{5, 60}, {30, 62}, {18, 80}}},
		{RD_AA_STOCHASTIC, 0x2a, {{110, 70}, {135, 72}, {120, 95}}},
		{RD_AA_GRID2, 0, {{40, 60}, {55, 62}, {45, 75}}},
		{RD_AA_GRID8, 0, {{60, 85}, {75, 87}, {65, 99}}},
		{RD_AA_GRID16, 0, {{85, 85}, {100, 87}, {90, 99}}},
		{RD_AA_ADAPTIVE, 0, {{120, 5}, {138, 8}, {125, 20}}},
	};
	static const struct rd_point dart[] = {{90, 40}, {110, 45}, {95, 58}};
	static const struct rd_point ends[] = {{5, 5}, {60, 40}, {10, 50}, {70, 10}};
	static const struct rd_point pair[] = {{20, 30}, {60, 30}, {40, 70},
					       {30, 40}, {70, 40}, {50, 80}};
	static const uint32_t three = 3, five = 5, pair_counts[] = {3, 3};

	rd_layer(c, 8, 6, 140, 100, 2, true);
	rd_clear(c, 0xff101820);
	rd_set_color(c, 0xffe0a040);
	rd_set_fill_rule(c, RD_FILL_EVEN_ODD);
	rd_polygon(c, two, two_counts, 2);
	rd_set_fill_rule(c, RD_FILL_NONZERO);
	rd_set_color(c, 0xc04080ff);
	rd_polygon(c, star, &five, 1);
	rd_set_stroke(c, 7.5f, RD_CAP_ROUND, RD_JOIN_ROUND, 4);
	rd_set_color(c, 0xff60e080);
	rd_polyline(c, zig, 4, false);
	rd_set_stroke(c, 5, RD_CAP_SQUARE, RD_JOIN_BEVEL, 4);
	rd_polyline(c, tri, 3, true);
	rd_set_stroke(c, 6, RD_CAP_BUTT, RD_JOIN_MITER, 1.5f);
	rd_polyline(c, hook, 3, false);
	rd_set_stroke(c, 1, RD_CAP_BUTT, RD_JOIN_MITER, 4);
	rd_set_color(c, 0xffffffff);
	rd_line(c, 3.5f, 95.2f, 137.1f, 2.25f);
	rd_set_aa(c, RD_AA_NONE, 0);
	rd_line(c, 2, 3, 130, 60);
	rd_polygon(c, dart, &three, 1);
	rd_set_aa(c, RD_AA_GRID4, 0);
	rd_set_clip(c, 60, 40, 50, 30);
	rd_set_color(c, 0x80ff2020);
	rd_rect(c, 40.6f, 20.2f, 50.5f, 40.3f);
	rd_reset_clip(c);
	for (size_t i = 0; i < sizeof(small) / sizeof(small[0]); i++) {
		rd_set_aa(c, small[i].aa, small[i].seed);
		rd_polygon(c, small[i].p, &three, 1);
	}
	rd_set_aa(c, RD_AA_EXACT, 0);
	rd_set_color(c, 0x9000ff80);
	rd_segments(c, ends, 2);
	rd_polygons(c, pair, pair_counts, 2);
	rd_present(c);
	rd_sync(c, NULL);
	rd_layer(c, 8, 6, 140, 100, -1, false);
	rd_layer(c, 12, 4, 140, 100, 3, true);
	rd_set_color(c, 0x8000ffff);
	rd_rect(c, 0, 0, 20.5f, 20.5f);
}

/* A scene file using every command shows what the same librasterd calls show. */
static void scene_file_equals_the_same_calls(void)
{
	const char *file = write_file("every.scene", every_command);
	const char *args[] = {"run", file, "run", "-", NULL};
	struct rd_conn *c = NULL;
	struct front want = {0};

	CHECK(rd_connect(ref.socket, &c) == 0, "connect to the reference daemon");
	if (!c)
		return;
	draw_every_command(c);
	CHECK(ref_show(c, &want), "reference frame");
	check_shows(args, &want, "scene file against librasterd");
	front_free(&want);
	rd_disconnect(c);
}

/*
 * Coordinates float32 cannot hold (1e7 + 0.5, 1e15 + 100.375 ...), with
 * edges crossing the display, in a scene file and in one-shot commands.
 */
static const char far_scene[] =
	"clear 0x000000\n"
	"color 0xc0ffffff\n"
	"polygon -10000000.5 -9999979.75 10000000.5 10000021.25 10000000.5 -10000000.5\n"
	"color 0x80ff8000\n"
	"polygon -1e15 1000000000000100.375 1e15 -999999999999899.625 1e15 1e15\n"
	"color 0xff00ff00\n"
	"segments -1e15 1000000000000140.625 1e15 -999999999999859.375\n"
	"rect -10000000.5 60.5 10000050.75 20\n";
static const char *const far_line[] = {"line", "-10000000.5", "-9999959.5", "10000001.5",
				       "10000042.5"};

/* far_scene and far_line through librasterd's double calls, or its float ones. */
static void draw_far(struct rd_conn *c, bool f64)
{
	static const struct rd_dpoint near7[3] = {
		{-10000000.5, -9999979.75}, {10000000.5, 10000021.25}, {10000000.5, -10000000.5}};
	static const struct rd_dpoint far15[3] = {
		{-1e15, 1e15 + 100.375}, {1e15, -1e15 + 100.375}, {1e15, 1e15}};
	static const struct rd_dpoint ends[2] = {{-1e15, 1e15 + 140.625}, {1e15, -1e15 + 140.625}};
	struct rd_point p[3], q[3], e[2];
	uint32_t three = 3;

	for (int i = 0; i < 3; i++) {
		p[i] = (struct rd_point){(float)near7[i].x, (float)near7[i].y};
		q[i] = (struct rd_point){(float)far15[i].x, (float)far15[i].y};
		e[i % 2] = (struct rd_point){(float)ends[i % 2].x, (float)ends[i % 2].y};
	}
	rd_clear(c, 0xff000000);
	rd_set_color(c, 0xc0ffffff);
	f64 ? rd_polygon_d(c, near7, &three, 1) : rd_polygon(c, p, &three, 1);
	rd_set_color(c, 0x80ff8000);
	f64 ? rd_polygon_d(c, far15, &three, 1) : rd_polygon(c, q, &three, 1);
	rd_set_color(c, 0xff00ff00);
	f64 ? rd_segments_d(c, ends, 1) : rd_segments(c, e, 1);
	f64 ? rd_rect_d(c, -10000000.5, 60.5, 10000050.75, 20)
	    : rd_rect(c, -10000000.5f, 60.5f, 10000050.75f, 20);
	f64 ? rd_line_d(c, -10000000.5, -9999959.5, 10000001.5, 10000042.5)
	    : rd_line(c, -10000000.5f, -9999959.5f, 10000001.5f, 10000042.5f);
}

/*
 * A scene file and a one-shot command with such coordinates show what the
 * double calls show, pixel for pixel, which is not what the float calls show.
 */
static void far_coordinates_equal_the_double_calls(void)
{
	const char *file = write_file("far.scene", far_scene);
	const char *args[] = {"run",	   file,	far_line[0], far_line[1],
			      far_line[2], far_line[3], far_line[4], "present",
			      "run",	   "-",		NULL};
	struct rd_conn *c = NULL;
	struct front want = {0}, narrowed = {0};

	CHECK(rd_connect(ref.socket, &c) == 0, "connect to the reference daemon");
	if (!c)
		return;
	draw_far(c, false);
	CHECK(ref_show(c, &narrowed), "float32 reference frame");
	draw_far(c, true);
	CHECK(ref_show(c, &want), "float64 reference frame");
	CHECK(want.xrgb && narrowed.xrgb && !same_as(&want, &narrowed),
	      "float32 draws the scene alike: it does not tell");
	check_shows(args, &want, "far scene against the double calls");
	front_free(&want);
	front_free(&narrowed);
	rd_disconnect(c);
}

/* Largest channel difference (1/255) of white-on-black f from coverage img. */
static double worst_vs_coverage(const struct front *f, const struct oracle_image *img)
{
	double worst = 0;

	for (int i = 0; i < W * H; i++) {
		for (int s = 0; s < 24; s += 8)
			worst = fmax(worst, fabs((f->xrgb[i] >> s & 0xff) - img->cov[i] * 255));
	}
	return worst;
}

static bool near_coverage(const struct front *f, const void *img)
{
	return worst_vs_coverage(f, img) <= 1.5;
}

/* Pixels of white-on-black f that are not what the mask says (ambiguous: either). */
static int mask_mismatches(const struct front *f, const struct oracle_mask *m)
{
	int bad = 0;

	for (int i = 0; i < W * H; i++) {
		bool on = f->xrgb[i] == 0xffffff, off = f->xrgb[i] == 0;

		bad += m->v[i] == ORACLE_IN ? !on : m->v[i] == ORACLE_OUT ? !off : !on && !off;
	}
	return bad;
}

static bool matches_mask(const struct front *f, const void *m)
{
	return mask_mismatches(f, m) == 0;
}

/*
 * Frames piped in one after another on one connection: a clear, then an
 * aliased even-odd polygon of two contours (the pixel-centre test), then
 * aliased lines (the exact Bresenham).
 */
static void piped_frames_match_the_oracle(void)
{
	static const struct oracle_pt poly[] = {{10.5, 10.25}, {150.75, 20.5}, {80.25, 110.5},
						{60.5, 30.5},  {120.25, 35.5}, {75.5, 80.75}};
	static const uint32_t counts[] = {3, 3};
	static const uint32_t red = 0xff0000;
	const char *args[] = {"run", "-", NULL};
	struct oracle_mask *m = oracle_mask_create(W, H), *lines = oracle_mask_create(W, H);
	struct front f;
	struct ctl r;
	char err[512];

	CHECK(m && lines && ctl_start(&r, args), "setup");
	if (!m || !lines)
		goto out;
	CHECK(ctl_write(&r, "clear 0xff0000\npresent\nsync\n"), "write frame 1");
	CHECK(front_wait(&d, &f, is_uniform, &red), "frame 1 is not all red");
	front_free(&f);
	CHECK(oracle_centres(m, poly, counts, 2, ORACLE_EVEN_ODD) == 0, "oracle");
	CHECK(ctl_write(&r, "aa none\nclear 0x000000\ncolor 0xffffff\nfill-rule even-odd\n"
			    "polygon 10.5 10.25 150.75 20.5 80.25 110.5 | "
			    "60.5 30.5 120.25 35.5 75.5 80.75\npresent\n"),
	      "write frame 2");
	CHECK(front_wait(&d, &f, matches_mask, m), "frame 2: %d pixels differ from the centre test",
	      f.xrgb ? mask_mismatches(&f, m) : -1);
	front_free(&f);
	CHECK(oracle_line(lines, (struct oracle_pt){-500.5, 7.25}, (struct oracle_pt){700.75, 99.5}) ==
			      0 &&
		      oracle_line(lines, (struct oracle_pt){30.5, 115.5},
				  (struct oracle_pt){45.25, 0.5}) == 0,
	      "oracle");
	CHECK(ctl_write(&r, "clear 0x000000\nline -500.5 7.25 700.75 99.5\n"
			    "line 30.5 115.5 45.25 0.5\npresent\nsync\n"),
	      "write frame 3");
	CHECK(front_wait(&d, &f, matches_mask, lines),
	      "frame 3: %d pixels differ from the exact Bresenham",
	      f.xrgb ? mask_mismatches(&f, lines) : -1);
	front_free(&f);
	CHECK(ctl_finish(&r, err, sizeof(err)) == 0 && !*err, "rasterctl failed: %s", err);
	settled_black();
out:
	oracle_mask_destroy(m);
	oracle_mask_destroy(lines);
}

/* Add the exact coverage of one contour to sum (the shapes do not overlap). */
static void add_area(struct oracle_image *sum, struct oracle_image *one,
		     const struct oracle_pt *p, uint32_t n)
{
	CHECK(oracle_area(one, p, &n, 1) == 0, "oracle");
	for (int i = 0; i < W * H; i++)
		sum->cov[i] += one->cov[i];
}

/*
 * The one-shot commands on the command line, antialiased: a polygon, a
 * rectangle and a hairline (a 1-px-wide rectangle), against exact areas.
 */
static void one_shot_commands_match_the_oracle(void)
{
	static const struct oracle_pt tri[] = {{10.25, 5.5}, {70.75, 20.25}, {30.5, 60.125}};
	static const struct oracle_pt rect[] = {{90.5, 10.25}, {150.25, 10.25}, {150.25, 40.75},
						{90.5, 40.75}};
	/* the hairline from (20.5, 100.25) to (140.5, 70.25): 1 px wide */
	const double len = hypot(120, -30), nx = 30 / len * 0.5, ny = 120 / len * 0.5;
	const struct oracle_pt hair[] = {{20.5 + nx, 100.25 + ny},
					 {140.5 + nx, 70.25 + ny},
					 {140.5 - nx, 70.25 - ny},
					 {20.5 - nx, 100.25 - ny}};
	const char *args[] = {"clear", "0x000000",  "color", "0xffffff", "poly",  "10.25", "5.5",
			      "70.75", "20.25",	    "30.5",  "60.125",	 "rect",  "90.5",  "10.25",
			      "59.75", "30.5",	    "line",  "20.5",	 "100.25", "140.5", "70.25",
			      "present", "run",	    "-",     NULL};
	struct oracle_image *sum = oracle_image_create(W, H), *one = oracle_image_create(W, H);
	struct front f = {0};
	struct ctl r;
	char err[512];

	CHECK(sum && one, "setup");
	if (!sum || !one)
		goto out;
	add_area(sum, one, tri, 3);
	add_area(sum, one, rect, 4);
	add_area(sum, one, hair, 4);
	CHECK(ctl_start(&r, args), "start rasterctl");
	CHECK(front_wait(&d, &f, near_coverage, sum), "%.2f/255 off the exact areas",
	      f.xrgb ? worst_vs_coverage(&f, sum) : 255);
	front_free(&f);
	CHECK(ctl_finish(&r, err, sizeof(err)) == 0 && !*err, "rasterctl failed: %s", err);
	settled_black();
out:
	oracle_image_destroy(sum);
	oracle_image_destroy(one);
}

/* The PNG at path as 0x00RRGGBB pixels (malloc'd), its size in *w, *h; NULL on failure. */
static uint32_t *read_png(const char *path, uint32_t *w, uint32_t *h)
{
	png_image img = {.version = PNG_IMAGE_VERSION};
	uint8_t *rgb = NULL;
	uint32_t *px = NULL;

	if (!png_image_begin_read_from_file(&img, path))
		return NULL;
	img.format = PNG_FORMAT_RGB;
	rgb = malloc(PNG_IMAGE_SIZE(img));
	px = malloc((size_t)img.width * img.height * 4);
	if (!rgb || !px || !png_image_finish_read(&img, NULL, rgb, 0, NULL)) {
		png_image_free(&img);
		free(rgb);
		free(px);
		return NULL;
	}
	for (size_t i = 0; i < (size_t)img.width * img.height; i++)
		px[i] = (uint32_t)rgb[3 * i] << 16 | (uint32_t)rgb[3 * i + 1] << 8 | rgb[3 * i + 2];
	*w = img.width;
	*h = img.height;
	free(rgb);
	return px;
}

/*
 * `snapshot OUT.png` after a piped scene saves the front page; with a
 * rectangle reaching off the display and drawing not yet presented, it
 * presents first and saves that part, black outside the display.
 */
static void snapshot_png_is_the_front_page(void)
{
	const char *png = write_file("whole.png", "");
	const char *part = write_file("part.png", "");
	const char *whole_args[] = {"run", "-", "snapshot", png, NULL};
	const char *part_args[] = {"clear",    "0xff336699", "color", "0x80ffcc00", "rect",
				   "5.5",      "4.25",	     "60",    "40",	    "snapshot",
				   part,       "-10",	     "-5",    "50",	    "40",
				   NULL};
	struct rd_conn *c = NULL;
	struct front f = {0}, want = {0};
	uint32_t *px, pw = 0, ph = 0;
	uint64_t next = settled_black() + 1;
	struct ctl r;
	char err[512];

	CHECK(ctl_start(&r, whole_args), "start rasterctl");
	CHECK(ctl_write(&r, "clear 0xff204060\ncolor 0xa0ff8000\n"
			    "polygon 10.3 8.7 150.2 30.1 40.5 112.4\npresent\n"),
	      "write the scene");
	CHECK(front_wait(&d, &f, is_past, &next), "the scene was not shown");
	CHECK(ctl_finish(&r, err, sizeof(err)) == 0 && !*err, "rasterctl failed: %s", err);
	px = read_png(png, &pw, &ph);
	CHECK(px && pw == W && ph == H, "not a %dx%d PNG: %ux%u", W, H, pw, ph);
	for (int i = 0; px && f.xrgb && pw == W && ph == H && i < W * H; i++) {
		if (px[i] != f.xrgb[i]) {
			CHECK(0, "PNG pixel (%d, %d) is 0x%06x, front page 0x%06x", i % W, i / W, px[i],
			      f.xrgb[i]);
			break;
		}
	}
	free(px);
	front_free(&f);
	settled_black();

	CHECK(ctl_run(part_args, err, sizeof(err)) == 0 && !*err, "rasterctl failed: %s", err);
	CHECK(rd_connect(ref.socket, &c) == 0, "connect to the reference daemon");
	if (!c)
		return;
	rd_clear(c, 0xff336699);
	rd_set_color(c, 0x80ffcc00);
	rd_rect(c, 5.5f, 4.25f, 60, 40);
	CHECK(ref_show(c, &want), "reference frame");
	px = read_png(part, &pw, &ph);
	CHECK(px && pw == 50 && ph == 40, "not a 50x40 PNG: %ux%u", pw, ph);
	for (int y = 0; px && want.xrgb && pw == 50 && ph == 40 && y < 40; y++) {
		for (int x = 0; x < 50; x++) {
			int dx = x - 10, dy = y - 5;
			uint32_t expect = dx < 0 || dy < 0 ? 0 : want.xrgb[dy * W + dx];

			if (px[y * 50 + x] != expect) {
				CHECK(0, "PNG pixel (%d, %d) is 0x%06x, expected 0x%06x", x, y,
				      px[y * 50 + x], expect);
				y = 40;
				break;
			}
		}
	}
	free(px);
	front_free(&want);
	rd_disconnect(c);
	settled_black();
}

/*
 * A snapshot bigger than the daemon could copy is refused at once, by size,
 * before rasterctl allocates it; no PNG is written.
 */
static void oversized_snapshot_is_refused(void)
{
	char err[1024], png[128];

	snprintf(png, sizeof(png), "%s/huge.png", dir);
	CHECK(ctl_run((const char *const[]){"snapshot", png, "0", "0", "4294967295", "1", NULL},
		      err, sizeof(err)) == 1,
	      "exit status");
	CHECK(strstr(err, "per client") != NULL, "not explained: %s", err);
	CHECK(access(png, F_OK) != 0, "a PNG was written");
}

/*
 * A line that does not parse stops the run with FILE:LINE and exit status 1:
 * the lines after it are not run, so the broken file does what the file cut
 * before that line does (same frames shown, same display at the end).
 */
static void bad_line_stops_the_run_there(void)
{
	static const char prefix[] = "# a comment, then a blank line\n\n"
				     "clear 0x00ff00\npresent\nsync\n";
	char broken[256], err[512], want[256];
	const char *cut, *file;
	uint64_t f0, f1, f2;

	snprintf(broken, sizeof(broken), "%srect 1 2 3\nclear 0xff0000\npresent\n", prefix);
	cut = write_file("cut.scene", prefix);
	f0 = settled_black();
	CHECK(ctl_run((const char *[]){"run", cut, NULL}, err, sizeof(err)) == 0 && !*err,
	      "the cut file failed: %s", err);
	f1 = settled_black();
	file = write_file("broken.scene", broken);
	CHECK(ctl_run((const char *[]){"run", file, "run", "-", NULL}, err, sizeof(err)) == 1,
	      "exit status not 1 for a bad line");
	snprintf(want, sizeof(want), "%s:6: ", file);
	CHECK(!strncmp(err, want, strlen(want)) && strstr(err, "argument"),
	      "message '%s' does not start with '%s' and say why", err, want);
	f2 = settled_black();
	CHECK(f2 - f1 == f1 - f0, "the broken file showed %llu frames, the cut one %llu",
	      (unsigned long long)(f2 - f1), (unsigned long long)(f1 - f0));
	CHECK(ctl_run((const char *[]){"frobnicate", NULL}, err, sizeof(err)) == 2 &&
		      strstr(err, "frobnicate"),
	      "an unknown command is not a usage error naming it: %s", err);
}

/* A refused request is named by its line; the lines after it are still drawn. */
static void refused_line_is_named_and_the_rest_drawn(void)
{
	const char *file = write_file("refused.scene", "clear 0x202020\n"
						       "layer 0 0 20000 20000 0\n"
						       "color 0xff0000\n"
						       "rect 10 10 30 20\n"
						       "present\n"
						       "sync\n");
	const char *args[] = {"run", file, "run", "-", NULL};
	struct rd_conn *c = NULL;
	struct front want = {0}, got = {0};
	char err[512], msg[160];
	struct ctl r;

	CHECK(rd_connect(ref.socket, &c) == 0, "connect to the reference daemon");
	if (!c)
		return;
	rd_clear(c, 0xff202020);
	rd_set_color(c, 0xffff0000);
	rd_rect(c, 10, 10, 30, 20);
	CHECK(ref_show(c, &want), "reference frame");
	CHECK(ctl_start(&r, args), "start rasterctl");
	CHECK(want.xrgb && front_wait(&d, &got, same_as, &want),
	      "the lines after the refusal were not drawn");
	check_same(&got, &want, "after a refusal");
	CHECK(ctl_finish(&r, err, sizeof(err)) == 1, "exit status not 1 after a refusal");
	snprintf(msg, sizeof(msg), "%s:2: refused (", file);
	CHECK(!strncmp(err, msg, strlen(msg)), "message '%s' does not start with '%s'", err, msg);
	settled_black();
	front_free(&got);
	front_free(&want);
	rd_disconnect(c);
}

/* w x h opaque pixels 0xffRRGGBB of the test's own. */
static uint32_t *opaque_pixels(uint32_t w, uint32_t h, uint32_t seed)
{
	uint32_t *px = malloc((size_t)w * h * 4);

	for (size_t i = 0; px && i < (size_t)w * h; i++)
		px[i] = 0xff000000u | (((uint32_t)(i + seed) * 2654435761u) >> 8);
	return px;
}

/* px (0xAARRGGBB) as an 8-bit RGBA PNG written by libpng at dir/name: its path. */
static const char *write_png(const char *name, const uint32_t *px, uint32_t w, uint32_t h)
{
	png_image img = {.version = PNG_IMAGE_VERSION, .width = w, .height = h,
			 .format = PNG_FORMAT_BGRA};
	const char *path = write_file(name, "");

	/* BGRA bytes are the little-endian 0xAARRGGBB */
	CHECK(px && png_image_write_to_file(&img, path, 0, px, (png_int_32)w * 4, NULL),
	      "write %s", path);
	return path;
}

/* What the display shows with px (w x h, opaque) at x, y over black. */
struct placed {
	const uint32_t *px;
	int32_t x, y;
	uint32_t w, h;
};

static uint32_t placed_at(const struct placed *p, int i)
{
	int64_t u = i % W - p->x, v = i / W - p->y;

	if (u < 0 || v < 0 || u >= p->w || v >= p->h)
		return 0;
	return p->px[v * p->w + u] & 0xffffff;
}

static int placed_mismatches(const struct front *f, const struct placed *p)
{
	int bad = 0;

	for (int i = 0; i < W * H; i++)
		bad += f->xrgb[i] != placed_at(p, i);
	return bad;
}

static bool shows_placed(const struct front *f, const void *p)
{
	return placed_mismatches(f, p) == 0;
}

/*
 * `image FILE X Y` shows the file's pixels exactly where it was put: a
 * 40 x 30 PNG (through the socket) inside the display, and a 300 x 260 one
 * (300 KiB, in a memfd) reaching off its top-left.
 */
static void image_shows_the_files_pixels(void)
{
	uint32_t *small = opaque_pixels(40, 30, 1), *large = opaque_pixels(300, 260, 2);
	const char *sp = write_png("small.png", small, 40, 30);
	const char *lp = write_png("large.png", large, 300, 260);
	const struct placed at_small = {small, 13, 21, 40, 30}, at_large = {large, -50, -70, 300, 260};
	const char *small_args[] = {"image", sp, "13", "21", "present", "run", "-", NULL};
	const char *large_args[] = {"image", lp,	"-50", "-70", "--filter",
				    "nearest", "present", "run", "-",	  NULL};
	struct front f = {0};
	struct ctl r;
	char err[512];

	CHECK(ctl_start(&r, small_args), "start rasterctl");
	CHECK(front_wait(&d, &f, shows_placed, &at_small), "small: %d pixels differ",
	      f.xrgb ? placed_mismatches(&f, &at_small) : -1);
	front_free(&f);
	CHECK(ctl_finish(&r, err, sizeof(err)) == 0 && !*err, "small: rasterctl failed: %s", err);
	settled_black();
	CHECK(ctl_start(&r, large_args), "start rasterctl");
	CHECK(front_wait(&d, &f, shows_placed, &at_large), "large: %d pixels differ",
	      f.xrgb ? placed_mismatches(&f, &at_large) : -1);
	front_free(&f);
	CHECK(ctl_finish(&r, err, sizeof(err)) == 0 && !*err, "large: rasterctl failed: %s", err);
	settled_black();
	free(small);
	free(large);
}

/* A scene of blend operators, images, a texture and a textured mesh. */
static const char texture_scene[] =
	"clear 0x204060\n"
	"image %s 5 5\n"
	"image %s 60 10 50 40 nearest\n"
	"blend multiply\n"
	"image %s 30.5 20.25 70 60 trilinear\n"
	"blend add\n"
	"texture 9 %s\n"
	"texture-use 9 bilinear repeat mirror\n"
	"mesh strip 10,70,0xffffff@0,0 90,75,0xffff80@2,0 15,115,0x80ffff@0,1.5 "
	"95,110,0xffffff@2,1.5\n"
	"texture-free 9\n"
	"blend dst-out\n"
	"color 0x80000000\n"
	"rect 100 60 30 30\n"
	"blend src-over\n"
	"present\n";

static void draw_texture_scene(struct rd_conn *c, const uint32_t *a, const uint32_t *b)
{
	const struct rd_vertex v[4] = {
		{10, 70, 0, 1, 0, 0, 0xffffffff}, {90, 75, 0, 1, 2, 0, 0xffffff80},
		{15, 115, 0, 1, 0, 1.5, 0xff80ffff}, {95, 110, 0, 1, 2, 1.5, 0xffffffff}};
	const uint32_t img = 0xffffffffu;

	rd_clear(c, 0xff204060);
	rd_texture(c, img, 40, 30, RD_TEXEL_ARGB8888, a, 40 * 4);
	rd_image(c, img, 5, 5, 40, 30, RD_FILTER_BILINEAR);
	rd_free_texture(c, img);
	rd_texture(c, img, 24, 16, RD_TEXEL_ARGB8888, b, 24 * 4);
	rd_image(c, img, 60, 10, 50, 40, RD_FILTER_NEAREST);
	rd_free_texture(c, img);
	rd_set_blend(c, RD_BLEND_MULTIPLY);
	rd_texture(c, img, 24, 16, RD_TEXEL_ARGB8888, b, 24 * 4);
	rd_image(c, img, 30.5, 20.25, 70, 60, RD_FILTER_TRILINEAR);
	rd_free_texture(c, img);
	rd_set_blend(c, RD_BLEND_ADD);
	rd_texture(c, 9, 40, 30, RD_TEXEL_ARGB8888, a, 40 * 4);
	rd_set_texture(c, 9, RD_FILTER_BILINEAR, RD_WRAP_REPEAT, RD_WRAP_MIRROR);
	rd_mesh(c, v, 4, NULL, 0, RD_TRIANGLE_STRIP, RD_VERTEX_COLOR | RD_VERTEX_UV);
	rd_free_texture(c, 9);
	rd_set_blend(c, RD_BLEND_DST_OUT);
	rd_set_color(c, 0x80000000);
	rd_rect(c, 100, 60, 30, 30);
	rd_set_blend(c, RD_BLEND_SRC_OVER);
}

/* The scene shows what the same librasterd calls show, pixel for pixel. */
static void texture_scene_equals_the_same_calls(void)
{
	uint32_t *a = opaque_pixels(40, 30, 3), *b = opaque_pixels(24, 16, 4);
	char text[sizeof(texture_scene) + 4 * 128];
	const char *file, *pa, *pb;
	struct rd_conn *c = NULL;
	struct front want = {0};

	/* some texels transparent and half, so that blending shows */
	for (int i = 0; b && i < 24 * 16; i += 3)
		b[i] = (b[i] & 0xffffff) | (uint32_t)(i * 37 % 256) << 24;
	pa = write_png("a.png", a, 40, 30);
	pb = write_png("b.png", b, 24, 16);
	snprintf(text, sizeof(text), texture_scene, pa, pb, pb, pa);
	file = write_file("texture.scene", text);
	CHECK(rd_connect(ref.socket, &c) == 0, "connect to the reference daemon");
	if (c && a && b) {
		draw_texture_scene(c, a, b);
		CHECK(ref_show(c, &want), "reference frame");
		CHECK(rd_sync(c, NULL) == 0, "the reference calls were refused");
		{
			const char *run_args[] = {"run", file, "run", "-", NULL};

			check_shows(run_args, &want, "texture scene against librasterd");
		}
	}
	front_free(&want);
	rd_disconnect(c);
	free(a);
	free(b);
}

/*
 * A truncated PNG, a missing one and one that is text, after a clear: exit
 * 1 naming the file, and nothing shown: as many frames come as when
 * rasterctl connects and draws nothing (`sync`), the display stays black.
 */
static void unreadable_png_draws_nothing(void)
{
	uint32_t *px = opaque_pixels(64, 64, 5);
	static char buf[64 * 1024];
	char good[128], cut[128], text[128], missing[128], err[512];
	const char *files[3] = {cut, missing, text};
	uint64_t before, after, idle;
	FILE *in, *out;
	size_t n = 0;

	/* write_file's paths are reused: keep copies */
	snprintf(good, sizeof(good), "%s", write_png("whole-png.png", px, 64, 64));
	snprintf(cut, sizeof(cut), "%s", write_file("cut.png", ""));
	snprintf(text, sizeof(text), "%s", write_file("text.png", "not a PNG\n"));
	snprintf(missing, sizeof(missing), "%s/missing.png", dir);
	in = fopen(good, "rb");
	out = fopen(cut, "wb");
	n = in ? fread(buf, 1, sizeof(buf), in) : 0;
	CHECK(n > 100 && n < sizeof(buf) && out && fwrite(buf, 1, n / 2, out) == n / 2,
	      "cut a PNG of %zu bytes", n);
	if (in)
		fclose(in);
	if (out)
		fclose(out);
	before = settled_black();
	CHECK(ctl_run((const char *[]){"sync", NULL}, err, sizeof(err)) == 0, "sync: %s", err);
	idle = settled_black() - before;
	for (int i = 0; i < 3; i++) {
		const char *args[] = {"clear", "0xffffff", "image", files[i], "0", "0", NULL};

		before = settled_black();
		CHECK(ctl_run(args, err, sizeof(err)) == 1, "%s: exit status not 1", files[i]);
		CHECK(strstr(err, files[i]) != NULL, "%s: not named: %s", files[i], err);
		after = settled_black();
		CHECK(after - before == idle, "%s: %llu frames shown, %llu without drawing", files[i],
		      (unsigned long long)(after - before), (unsigned long long)idle);
	}
	free(px);
}

/* A star written to the stencil alone, aliased; then an opaque rectangle and a band where it is 1.
 */
static const char star_scene[] =
	"clear 0x203040\n"
	"aa none\n"
	"stencil always 1 pass=replace\n"
	"colorwrite off\n"
	"color 0xffffff\n"
	"polygon 80 8 93.5 41.4 129.5 41.4 100.9 63.6 111.7 98.6 80 78 48.3 98.6 59.1 63.6 "
	"30.5 41.4 66.5 41.4\n"
	"colorwrite on\n"
	"stencil equal 1 0xff fail=keep pass=keep wmask=0\n"
	"aa exact\n"
	"color 0xe0a040\n"
	"rect 0 0 160 120\n"
	"color 0x8040c0ff\n"
	"polygon 0 60.5 160 20.25 160 50 0 90\n"
	"stencil off\n"
	"color 0xffffff\n"
	"rect 2 2 10 10\n"
	"present\n";

/* star_scene drawn with the raster library into px (W * H, premultiplied): 0 or -1. */
static int draw_star_locally(uint32_t *px)
{
	static const struct raster_point star[10] = {
		{80, 8},  {93.5, 41.4}, {129.5, 41.4}, {100.9, 63.6}, {111.7, 98.6},
		{80, 78}, {48.3, 98.6}, {59.1, 63.6},  {30.5, 41.4},  {66.5, 41.4}};
	static const struct raster_point band[4] = {{0, 60.5}, {160, 20.25}, {160, 50}, {0, 90}};
	const uint32_t ten = 10, four = 4;
	struct raster_stencil_test write = {RASTER_STENCIL_ALWAYS,  1,	 0xff, RASTER_STENCIL_KEEP,
					    RASTER_STENCIL_REPLACE, 0xff};
	struct raster_stencil_test test = {RASTER_STENCIL_EQUAL, 1, 0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_KEEP,	 0};
	struct raster_stencil st = {calloc(W * H, 1), W, H, W};
	struct raster_target t = {&st, &write, NULL, NULL, RASTER_MASK_REPLACE, true};
	struct raster_surface s = {px, W, H, W, {0, 0, W, H}, NULL};
	struct raster_style style = raster_style_default();
	struct raster_ctx *ctx = raster_ctx_create();
	int err = ctx && st.v ? raster_clear(&s, NULL, 0xff203040) : -1;

	s.target = &t;
	style.aa = RASTER_AA_NONE;
	style.color = 0xffffffff;
	err = err ? err : raster_fill_polygon(ctx, &s, star, &ten, 1, &style);
	t.stencil_test = &test;
	t.no_color = false;
	style.aa = RASTER_AA_EXACT;
	style.color = 0xffe0a040;
	err = err ? err : raster_fill_rect(ctx, &s, 0, 0, W, H, &style);
	style.color = 0x8040c0ff;
	err = err ? err : raster_fill_polygon(ctx, &s, band, &four, 1, &style);
	s.target = NULL;
	style.color = 0xffffffff;
	err = err ? err : raster_fill_rect(ctx, &s, 2, 2, 10, 10, &style);
	raster_ctx_destroy(ctx);
	free(st.v);
	return err ? -1 : 0;
}

/* A stencil star scene file shows what the raster library draws with the same stencil. */
static void stencil_star_scene_equals_the_raster_library(void)
{
	const char *file = write_file("star.scene", star_scene);
	const char *args[] = {"run", file, "run", "-", NULL};
	uint32_t *px = calloc(W * H, 4);
	struct front want = {.width = W, .height = H, .xrgb = px};
	int star = 0, outside = 0;

	CHECK(px && draw_star_locally(px) == 0, "drawn locally");
	if (!px)
		return;
	for (int i = 0; i < W * H; i++) {
		px[i] &= 0xffffff;
		star += px[i] == 0xe0a040;
		outside += px[i] == 0x203040;
	}
	CHECK(star > 1000 && outside > 5000,
	      "the stencil clips: %d pixels of the star's colour, "
	      "%d of the background",
	      star, outside);
	check_shows(args, &want, "stencil star scene against the raster library");
	free(px);
}

/* Run rasterctl with args to the end, its standard output in out: the exit status. */
static int ctl_output(const char *const *args, char *out, size_t cap)
{
	char path[128], err[512];
	int fd, saved, status;
	size_t n = 0;
	FILE *f;

	snprintf(path, sizeof(path), "%s/stdout.txt", dir);
	fflush(stdout);
	fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
	saved = dup(1);
	if (fd < 0 || saved < 0 || dup2(fd, 1) < 0)
		return -1;
	close(fd);
	status = ctl_run(args, err, sizeof(err));
	dup2(saved, 1);
	close(saved);
	f = fopen(path, "r");
	if (f) {
		n = fread(out, 1, cap - 1, f);
		fclose(f);
	}
	out[n] = '\0';
	CHECK(!*err, "rasterctl wrote to stderr: %s", err);
	return status;
}

/* `info`, clearstencil, `info` on one connection: the stencil's bytes 0, then 8 bits a pixel. */
static void info_shows_the_stencil_bytes(void)
{
	const char *args[] = {"info", "clearstencil", "0", "info", NULL};
	unsigned long long v[3] = {1, 1, 1};
	char out[4096];
	const char *p = out;
	int n = 0;

	CHECK(ctl_output(args, out, sizeof(out)) == 0, "rasterctl failed: %s", out);
	while (n < 3 && (p = strstr(p, "memory    stencil ")) &&
	       sscanf(p, "memory    stencil %llu bytes", &v[n]) == 1) {
		n++;
		p++;
	}
	CHECK(n == 2 && v[0] == 0 && v[1] == (unsigned long long)W * H,
	      "%d stencil lines: %llu, %llu bytes", n, v[0], v[1]);
	CHECK(strstr(out, " buffers panel") && strstr(out, "memory    total "), "caps and total: %s",
	      out);
	settled_black();
}

static void remove_dir(void)
{
	static const char *const files[] = {"every.scene",   "whole.png",     "part.png",
					    "cut.scene",     "broken.scene",  "refused.scene",
					    "far.scene",     "small.png",     "large.png",
					    "a.png",	     "b.png",	      "texture.scene",
					    "whole-png.png", "cut.png",	      "text.png",
					    "star.scene",    "stdout.txt"};
	char path[128];

	for (size_t i = 0; i < sizeof(files) / sizeof(files[0]); i++) {
		snprintf(path, sizeof(path), "%s/%s", dir, files[i]);
		unlink(path);
	}
	rmdir(dir);
}

int main(void)
{
	signal(SIGPIPE, SIG_IGN);
	snprintf(dir, sizeof(dir), "/tmp/rasterctl-test-XXXXXX");
	if (!mkdtemp(dir) || daemon_start(&d, "160x120", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	if (daemon_start(&ref, "160x120", NULL) < 0) {
		printf("not ok - daemon_start (reference)\n");
		daemon_stop(&d);
		return 1;
	}
	RUN(scene_file_equals_the_same_calls);
	RUN(far_coordinates_equal_the_double_calls);
	RUN(piped_frames_match_the_oracle);
	RUN(one_shot_commands_match_the_oracle);
	RUN(snapshot_png_is_the_front_page);
	RUN(oversized_snapshot_is_refused);
	RUN(bad_line_stops_the_run_there);
	RUN(refused_line_is_named_and_the_rest_drawn);
	RUN(image_shows_the_files_pixels);
	RUN(texture_scene_equals_the_same_calls);
	RUN(unreadable_png_draws_nothing);
	RUN(stencil_star_scene_equals_the_raster_library);
	RUN(info_shows_the_stencil_bytes);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	CHECK(daemon_stop(&ref) == 0, "reference daemon did not exit cleanly");
	remove_dir();
	return check_done();
}
