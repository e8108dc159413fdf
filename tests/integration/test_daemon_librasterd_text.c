/* SPDX-License-Identifier: MIT */
/*
 * librasterd's and rasterctl's fonts and text against the real daemon on
 * the mem backend, read back by snapshot. rd_text_measure's ink box holds
 * every pixel rd_text then changes, upright and turned, and is no larger
 * than they need (each side within a pixel and a half of a changed
 * pixel); the advance of a line is where the next one starts ("HH" is
 * "H", then "H" at its advance, pixel for pixel); a font
 * uploaded as bytes (rd_font_data), a font opened by path and the
 * daemon's fontconfig match for the same file draw the same pixels, pixel
 * for pixel; refusals (a font id never opened, invalid UTF-8 naming its
 * offset, a size past 4096 px after the matrix, a matrix of zeros, a
 * language that is no tag, a file that is no font, a memfd without seals) come back from rd_sync with their errno and request number and
 * draw nothing, and a refused measure returns at once. rasterctl's
 * `measure` prints the library's numbers exactly, and its refusals name
 * their argument. The fonts are found with fc-match.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "harness.h"
#include "rasterd.h"

#define W 240
#define H 120
#define BG 0xff000000u

static struct daemon d;
static char font_path[512];

/* The file fontconfig gives for pattern, into path: true when it names a readable file. */
static bool fc_match(const char *pattern, char *path, size_t cap)
{
	char cmdline[256];
	FILE *p;
	size_t n;

	snprintf(cmdline, sizeof(cmdline), "fc-match -f '%%{file}' '%s' 2>/dev/null", pattern);
	p = popen(cmdline, "r");
	if (!p)
		return false;
	n = fread(path, 1, cap - 1, p);
	path[n] = '\0';
	pclose(p);
	return n > 0 && access(path, R_OK) == 0;
}

static struct rd_conn *open_conn(void)
{
	struct rd_conn *c = NULL;

	CHECK(rd_connect(d.socket, &c) == 0, "connect");
	return c;
}

/* Present, wait until shown, copy the display into px (W * H): 0 or -errno. */
static int show(struct rd_conn *c, uint32_t *px)
{
	int64_t frame = rd_present(c);
	int ret =
		frame < 0 ? (int)frame : rd_wait_presented(c, (uint32_t)frame, HARNESS_TIMEOUT_MS);

	return ret ? ret : rd_snapshot(c, 0, 0, W, H, px);
}

/* The box of the pixels that are not BG: false when there are none. */
static bool changed_box(const uint32_t *px, int *x0, int *y0, int *x1, int *y1)
{
	*x0 = W;
	*y0 = H;
	*x1 = *y1 = -1;
	for (int y = 0; y < H; y++) {
		for (int x = 0; x < W; x++) {
			if (px[y * W + x] == BG)
				continue;
			*x0 = x < *x0 ? x : *x0;
			*y0 = y < *y0 ? y : *y0;
			*x1 = x > *x1 ? x : *x1;
			*y1 = y > *y1 ? y : *y1;
		}
	}
	return *x1 >= 0;
}

/*
 * Draw text at (x, y) in style s on a black layer and compare the pixels
 * it changed with what rd_text_measure said: every one inside the ink box
 * (pixel [i, i + 1) meets the box), each side of the box within 1.5 px of
 * the changed pixels' (no box much larger than the ink).
 */
static void ink_holds_the_pixels(struct rd_conn *c, double x, double y, const char *text,
				 const struct rd_text_style *s, const char *what)
{
	static uint32_t px[W * H];
	struct rd_text_extents e;
	int bx0, by0, bx1, by1;

	rd_clear(c, BG);
	rd_set_color(c, 0xffffffff);
	CHECK(rd_text_measure(c, x, y, text, strlen(text), s, &e, NULL) == 0, "%s: measured", what);
	CHECK(e.glyphs == strlen(text) && e.ink_x0 < e.ink_x1 && e.ink_y0 < e.ink_y1,
	      "%s: %u glyphs, ink %g %g %g %g", what, e.glyphs, e.ink_x0, e.ink_y0, e.ink_x1,
	      e.ink_y1);
	CHECK(rd_text(c, x, y, text, strlen(text), s) == 0 && show(c, px) == 0, "%s: drawn",
	      what);
	CHECK(changed_box(px, &bx0, &by0, &bx1, &by1), "%s: nothing drawn", what);
	printf("# %s: ink box %.3f %.3f .. %.3f %.3f, changed pixels %d,%d .. %d,%d\n", what,
	       e.ink_x0, e.ink_y0, e.ink_x1, e.ink_y1, bx0, by0, bx1 + 1, by1 + 1);
	CHECK(bx0 + 1 > e.ink_x0 && by0 + 1 > e.ink_y0 && bx1 < e.ink_x1 && by1 < e.ink_y1,
	      "%s: pixels %d,%d .. %d,%d outside the ink box %g %g %g %g", what, bx0, by0, bx1,
	      by1, e.ink_x0, e.ink_y0, e.ink_x1, e.ink_y1);
	CHECK(e.ink_x0 > bx0 - 1.5 && e.ink_y0 > by0 - 1.5 && e.ink_x1 < bx1 + 2.5 &&
		      e.ink_y1 < by1 + 2.5,
	      "%s: ink box %g %g %g %g larger than the pixels %d,%d .. %d,%d", what, e.ink_x0,
	      e.ink_y0, e.ink_x1, e.ink_y1, bx0, by0, bx1, by1);
}

static void test_measure_then_draw(void)
{
	struct rd_conn *c = open_conn();
	struct rd_text_style s = rd_text_style_default(1);
	const double a = 30 * (3.14159265358979323846 / 180);

	if (!c)
		return;
	CHECK(rd_info(c)->caps & RD_CAPS_TEXT, "caps 0x%x without text", rd_info(c)->caps);
	CHECK(rd_font_open(c, 1, font_path, 0) == 0 && rd_sync(c, NULL) == 0, "font by path");
	s.size = 24;
	ink_holds_the_pixels(c, 10, 40, "Hamburgefonstiv", &s, "upright");
	s.m[0] = cos(a);
	s.m[1] = -sin(a);
	s.m[2] = sin(a);
	s.m[3] = cos(a);
	s.size = 18;
	ink_holds_the_pixels(c, 20, 20, "Rotated", &s, "turned 30 degrees");
	s = rd_text_style_default(1);
	s.size = 20;
	s.align = RD_ALIGN_CENTER;
	s.baseline = RD_BASELINE_MIDDLE;
	ink_holds_the_pixels(c, W / 2.0, H / 2.0, "centred", &s, "centre, middle");
	rd_disconnect(c);
}

/*
 * "HH" drawn at once and "H", then "H" at the first's advance (no kerning
 * between them, no overlap): the advance is where the next glyph starts.
 */
static void test_advance_is_where_the_next_starts(void)
{
	static uint32_t one[W * H], two[W * H];
	struct rd_conn *c = open_conn();
	struct rd_text_style s = rd_text_style_default(1);
	struct rd_text_extents a;
	long diff = 0;

	if (!c)
		return;
	s.size = 40;
	CHECK(rd_font_open(c, 1, font_path, 0) == 0, "font");
	rd_clear(c, BG);
	rd_set_color(c, 0xffffffff);
	CHECK(rd_text_measure(c, 10, 60, "H", 1, &s, &a, NULL) == 0 && a.advance_x > 20 &&
		      a.advance_y == 0,
	      "H's advance %g, %g", a.advance_x, a.advance_y);
	rd_text(c, 10, 60, "HH", 2, &s);
	CHECK(show(c, one) == 0, "HH");
	rd_clear(c, BG);
	rd_text(c, 10, 60, "H", 1, &s);
	rd_text(c, 10 + a.advance_x, 60, "H", 1, &s);
	CHECK(show(c, two) == 0, "H, H");
	for (int i = 0; i < W * H; i++)
		diff += pixel_diff(one[i], two[i]);
	CHECK(diff == 0, "H H at the advance differs from HH by %ld levels in all", diff);
	rd_disconnect(c);
}

/* The bytes of path, malloc'd, in *len; NULL on failure. */
static void *slurp(const char *path, size_t *len)
{
	int fd = open(path, O_RDONLY | O_CLOEXEC);
	struct stat st;
	void *p = NULL;

	if (fd >= 0 && fstat(fd, &st) == 0 && (p = malloc((size_t)st.st_size)) &&
	    read(fd, p, (size_t)st.st_size) != st.st_size) {
		free(p);
		p = NULL;
	}
	if (fd >= 0)
		close(fd);
	*len = p ? (size_t)st.st_size : 0;
	return p;
}

/* The same line in fonts 1, 2, 3 (path, bytes, pattern): the same pixels. */
static void test_font_by_data_path_and_pattern_draw_alike(void)
{
	static uint32_t px[3][W * H];
	static const char text[] = "Quartz glyph jobs \xd8\xb3\xd9\x84\xd8\xa7\xd9\x85";
	struct rd_conn *c = open_conn();
	struct rd_text_style s = rd_text_style_default(1);
	size_t len;
	void *bytes = slurp(font_path, &len);
	int x0, y0, x1, y1;

	if (!c || !bytes) {
		CHECK(bytes, "cannot read %s", font_path);
		rd_disconnect(c);
		free(bytes);
		return;
	}
	s.size = 17.5;
	CHECK(rd_font_open(c, 1, font_path, 0) == 0 && rd_font_data(c, 2, bytes, len, 0) == 0 &&
		      rd_font_match(c, 3, "DejaVu Sans") == 0 && rd_sync(c, NULL) == 0,
	      "fonts by path, by bytes, by pattern");
	rd_set_color(c, 0xffe0c080);
	for (uint32_t f = 1; f <= 3; f++) {
		s.font = f;
		rd_clear(c, BG);
		rd_text(c, 4.25, 50.5, text, strlen(text), &s);
		CHECK(show(c, px[f - 1]) == 0, "font %u drawn", f);
	}
	CHECK(changed_box(px[0], &x0, &y0, &x1, &y1) && x1 - x0 > 100, "a line drawn");
	CHECK(!memcmp(px[0], px[1], sizeof(px[0])), "bytes and path draw alike");
	CHECK(!memcmp(px[0], px[2], sizeof(px[0])), "pattern and path draw alike");
	rd_font_close(c, 2);
	rd_text(c, 0, 0, "x", 1, &(struct rd_text_style){.font = 2, .size = 9, .m = {1, 0, 0, 1}});
	CHECK(rd_sync(c, NULL) == -EBADFD, "a closed font is no font");
	rd_disconnect(c);
	free(bytes);
}

/* Sync: the errno, with the request number want and, when words, the text naming them. */
static void refused_as(struct rd_conn *c, int err, uint32_t want, const char *words,
		       const char *what)
{
	struct rd_error e;
	int ret = rd_sync(c, &e);

	CHECK(ret == err && e.request == want && (!words || strstr(e.message, words)),
	      "%s: %d (%s), request %u of %u: '%s'", what, ret, strerror(-ret), e.request, want,
	      e.message);
}

static void test_refusals(void)
{
	static uint32_t before[W * H], after[W * H];
	struct rd_conn *c = open_conn();
	struct rd_text_style s = rd_text_style_default(1);
	struct rd_text_extents e;
	struct rd_error er;
	int fd = memfd_create("font", MFD_CLOEXEC);
	char notfont[] = "not a font at all, just words";

	if (!c || fd < 0) {
		rd_disconnect(c);
		return;
	}
	CHECK(write(fd, notfont, sizeof(notfont)) == (ssize_t)sizeof(notfont), "memfd");
	rd_clear(c, BG);
	CHECK(show(c, before) == 0, "before");
	rd_set_color(c, 0xffffffff);
	rd_text(c, 10, 40, "no font", 7, &s);
	refused_as(c, -EBADFD, rd_last_request(c), NULL, "a font never opened");
	CHECK(rd_font_open(c, 1, font_path, 0) == 0 && rd_sync(c, NULL) == 0, "font");
	rd_text(c, 10, 40, "ab\xff" "cd", 5, &s);
	refused_as(c, -EINVAL, rd_last_request(c), "2", "invalid UTF-8 at byte 2");
	rd_text(c, 10, 40, "ab\xc3", 3, &s);
	refused_as(c, -EINVAL, rd_last_request(c), "2", "a sequence cut at byte 2");
	s.size = 1e6;
	rd_text(c, 10, 40, "big", 3, &s);
	refused_as(c, -E2BIG, rd_last_request(c), NULL, "size 1e6");
	s.size = 4000;
	s.m[0] = s.m[3] = 2;
	rd_text(c, 10, 40, "big", 3, &s);
	refused_as(c, -E2BIG, rd_last_request(c), NULL, "4000 px scaled twice by the matrix");
	s.size = 10;
	s.m[0] = s.m[3] = 0;
	rd_text(c, 10, 40, "flat", 4, &s);
	refused_as(c, -EINVAL, rd_last_request(c), NULL, "a matrix of zeros");
	s = rd_text_style_default(1);
	s.language = "a_b";
	rd_text(c, 10, 40, "lang", 4, &s);
	refused_as(c, -EINVAL, rd_last_request(c), "language", "a language tag with '_'");
	s = rd_text_style_default(1);
	rd_font_open(c, 5, "/nonexistent/font.ttf", 0);
	CHECK(rd_sync(c, &er) < 0 && er.request == rd_last_request(c) - 1, "no such file: '%s'",
	      er.message);
	rd_font_memfd(c, 6, fd, 0, sizeof(notfont), 0);
	CHECK(rd_sync(c, &er) < 0 && er.request == rd_last_request(c) - 1,
	      "a memfd without seals: '%s'", er.message);
	rd_font_data(c, 6, notfont, sizeof(notfont), 0);
	CHECK(rd_sync(c, &er) < 0 && er.request == rd_last_request(c) - 1,
	      "sealed bytes that are no font: '%s'", er.message);
	CHECK(rd_text_measure(c, 0, 0, "\xe2\x82", 2, &s, &e, &er) == -EINVAL && e.glyphs == 0 &&
		      er.request == rd_last_request(c) && er.code == RD_REFUSED_VALUE &&
		      strstr(er.message, "0"),
	      "a refused measure returns at once, naming its offset: '%s'", er.message);
	CHECK(rd_sync(c, NULL) == 0, "and not again by rd_sync");
	CHECK(show(c, after) == 0 && !memcmp(before, after, sizeof(before)),
	      "nothing drawn by what was refused");
	rd_disconnect(c);
	close(fd);
}

/* Run rasterctl on d's socket with args: its exit status, stdout in out, stderr in err. */
static int run_rasterctl(const char *const *args, char *out, char *err, size_t cap)
{
	const char *argv[24] = {"rasterctl", "--socket", d.socket};
	int po[2], pe[2], status = -1;
	size_t lo = 0, le = 0;
	ssize_t n;
	pid_t pid;

	for (int i = 0; args[i] && i < 20; i++)
		argv[i + 3] = args[i];
	if (pipe(po) || pipe(pe))
		return -1;
	pid = fork();
	if (pid == 0) {
		dup2(po[1], 1);
		dup2(pe[1], 2);
		execv(RASTERCTL_BIN, (char *const *)argv);
		_exit(127);
	}
	close(po[1]);
	close(pe[1]);
	while (lo + 1 < cap && (n = read(po[0], out + lo, cap - 1 - lo)) > 0)
		lo += (size_t)n;
	while (le + 1 < cap && (n = read(pe[0], err + le, cap - 1 - le)) > 0)
		le += (size_t)n;
	out[lo] = err[le] = '\0';
	close(po[0]);
	close(pe[0]);
	waitpid(pid, &status, 0);
	return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* `measure`'s line as rd_text_measure's numbers print, exactly. */
static bool same_extents(const char *line, const struct rd_text_extents *e)
{
	struct rd_text_extents p;

	return sscanf(line, "advance %lf %lf ink %lf %lf %lf %lf ascent %lf descent %lf gap %lf "
			    "glyphs %u",
		      &p.advance_x, &p.advance_y, &p.ink_x0, &p.ink_y0, &p.ink_x1, &p.ink_y1,
		      &p.ascent, &p.descent, &p.line_gap, &p.glyphs) == 10 &&
	       p.advance_x == e->advance_x && p.advance_y == e->advance_y &&
	       p.ink_x0 == e->ink_x0 && p.ink_y0 == e->ink_y0 && p.ink_x1 == e->ink_x1 &&
	       p.ink_y1 == e->ink_y1 && p.ascent == e->ascent && p.descent == e->descent &&
	       p.line_gap == e->line_gap && p.glyphs == e->glyphs;
}

static void test_rasterctl(void)
{
	static char out[8192], err[8192];
	struct rd_conn *c = open_conn();
	struct rd_text_style s = rd_text_style_default(1);
	struct rd_text_extents e;
	int status;

	if (!c)
		return;
	s.size = 21;
	s.align = RD_ALIGN_RIGHT;
	s.m[0] = s.m[3] = 0;
	s.m[1] = -1;
	s.m[2] = 1;
	CHECK(rd_font_open(c, 1, font_path, 0) == 0 &&
		      rd_text_measure(c, 100, 20, "clear text", 10, &s, &e, NULL) == 0,
	      "the library's measure");
	status = run_rasterctl(
		(const char *const[]){"font", "7", font_path, "measure", "100", "20", "clear text",
				      "size=21", "align=right", "rotate=90", "font=7", NULL},
		out, err, sizeof(out));
	CHECK(status == 0 && same_extents(out, &e), "rasterctl measure: %d, '%s', '%s'", status,
	      out, err);
	status = run_rasterctl((const char *const[]){"font", "3", "--data", font_path, "measure",
						     "100", "20", "clear text", "size=21",
						     "align=right", "rotate=90", NULL},
			       out, err, sizeof(out));
	CHECK(status == 0 && same_extents(out, &e), "font --data: %d, '%s', '%s'", status, out,
	      err);
	status = run_rasterctl((const char *const[]){"text", "1", "2", "\xff", "present", NULL},
			       out, err, sizeof(out));
	CHECK(status == 1 && strstr(err, "argument 3: refused (Invalid argument)"),
	      "invalid UTF-8 refused, naming the command: %d, '%s'", status, err);
	status = run_rasterctl((const char *const[]){"text", "1", "2", "x", "align=up", NULL}, out,
			       err, sizeof(out));
	CHECK(status == 1 && strstr(err, "start center end left right") && !*out,
	      "an unknown align names the known ones: %d, '%s'", status, err);
	status = run_rasterctl((const char *const[]){"font", "1", "--data", "/nonexistent.ttf",
						     NULL},
			       out, err, sizeof(out));
	CHECK(status == 1 && strstr(err, "/nonexistent.ttf: No such file"),
	      "a font file that is not there: %d, '%s'", status, err);
	status = run_rasterctl((const char *const[]){"measure", "0", "0", "Hi", NULL}, out, err,
			       sizeof(out));
	CHECK(status == 0 && !strncmp(out, "advance ", 8) && strstr(out, "glyphs 2"),
	      "without a font, the daemon's sans-serif: %d, '%s', '%s'", status, out, err);
	rd_disconnect(c);
}

int main(void)
{
	char size[16];

	if (!fc_match("DejaVu Sans", font_path, sizeof(font_path))) {
		printf("not ok - fc-match finds no DejaVu Sans (fonts-dejavu-core)\n");
		return 1;
	}
	snprintf(size, sizeof(size), "%dx%d", W, H);
	if (daemon_start(&d, size, NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(test_measure_then_draw);
	RUN(test_advance_is_where_the_next_starts);
	RUN(test_font_by_data_path_and_pattern_draw_alike);
	RUN(test_refusals);
	RUN(test_rasterctl);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
