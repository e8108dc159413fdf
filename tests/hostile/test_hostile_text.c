// SPDX-License-Identifier: MIT
/*
 * Text that costs as much as the limits allow, against the real daemon on
 * its default output (mem, 800x480), each with a well-behaved client
 * presenting frames beside it (tests/hostile/attack.h): 64 KiB texts at
 * 4000 px, turned and squeezed so that every glyph lands on the screen;
 * 10,000 combining marks on one base at 1000 px, each filled straight
 * onto the layer (too large for the glyph cache); 2,000 fonts opened and
 * closed; fonts past the memory limit, from files and from a 64 MiB memfd;
 * texts of a megabyte, the largest message.
 * The other client's frames must stay within the suite's bounds
 * (attack_check.h), the attacker must get its answer (drawn, or LIMIT at
 * once), the daemon's memory must come back once the attacker leaves
 * (within the glyph cache's bound of what it held idle with fontconfig
 * loaded), and SIGTERM during a long text must end the daemon promptly.
 *
 * Shaping a text is one call of the engine (text_layout_make), which the
 * daemon cannot cut into parts: an attack made of such texts is allowed,
 * on top of the bounds, 1.5 times what that call takes in this process
 * for the same text (timed here before any attack, the best of three;
 * the daemon's runs beside the watch and this process on shared cores).
 */
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "attack.h"
#include "probe.h"
#include "attack_check.h"
#include "text.h"

#define W 800
#define H 480
#define SIGTERM_MS 100.0

static struct daemon d;
static long idle_rss_kb;
static struct text_engine *engine;
static struct text_font *sans;
/* What one layout of each attack's text takes in this process, timed before any attack. */
static double rotated_ms, squeezed_ms, marks_ms;

static void font_open(struct client *c, uint32_t id, uint32_t kind, const char *name)
{
	struct proto_font_open f = {id, kind, 0, (uint32_t)strlen(name)};

	client_send(c, PROTO_FONT_OPEN, 0, &f, sizeof(f), name, strlen(name));
}

/* n bytes of UTF-8 text: printable ASCII, a different letter at each byte. */
static char *ascii(size_t n)
{
	char *u = malloc(n);

	for (size_t i = 0; u && i < n; i++)
		u[i] = (char)('A' + (i * 37) % 58);
	return u;
}

/* The best of three text_layout_make of u at size and m in this process, in ms. */
static double layout_ms(double size, const double m[4], const char *u, size_t len)
{
	struct text_params p = text_params_default(sans);
	double best = INFINITY;

	p.size = size;
	memcpy(p.m, m, sizeof(p.m));
	for (int i = 0; sans && i < 3; i++) {
		struct text_layout *l = NULL;
		const char *why = NULL;
		double t0 = attack_now_ms();

		if (text_layout_make(engine, &p, u, len, &l, &why) == 0)
			best = fmin(best, attack_now_ms() - t0);
		text_layout_destroy(l);
	}
	return isfinite(best) ? best : 0;
}

static void send_text(struct client *c, double size, double x, double y, const double m[4],
		      const char *u, size_t len)
{
	struct proto_text t = {.font = 1, .size = size, .x = x, .y = y, .len = (uint32_t)len};

	memcpy(t.m, m, sizeof(t.m));
	client_send(c, PROTO_TEXT, 0, &t, sizeof(t), u, len);
}

/*
 * Each attack sends its requests to c and returns what one layout of its
 * text takes here; with c NULL it times that first (warm_up).
 */

/* 64 KiB at 4000 px turned 30 degrees through the middle of the screen, four times. */
static double big_rotated(struct client *c)
{
	const double m[4] = {cos(0.52), -sin(0.52), sin(0.52), cos(0.52)};
	char *u = ascii(PROTO_MAX_TEXT);

	if (!c)
		rotated_ms = u ? layout_ms(4000, m, u, PROTO_MAX_TEXT) : 0;
	else
		font_open(c, 1, PROTO_FONT_PATTERN, "DejaVu Sans");
	for (int i = 0; c && u && i < 4; i++)
		send_text(c, 4000, -2000 + 500 * i, 2000, m, u, PROTO_MAX_TEXT);
	free(u);
	return rotated_ms;
}

/*
 * 64 KiB at 4000 px squeezed 1/2000 along the line: every one of its
 * 65,536 glyphs on the screen, each 2 px wide and 4000 px tall.
 */
static double big_squeezed(struct client *c)
{
	const double m[4] = {1.0 / 2000, 0, 0, 1};
	char *u = ascii(PROTO_MAX_TEXT);

	if (!c)
		squeezed_ms = u ? layout_ms(4000, m, u, PROTO_MAX_TEXT) : 0;
	else if (u) {
		font_open(c, 1, PROTO_FONT_PATTERN, "DejaVu Sans");
		send_text(c, 4000, 10, 3000, m, u, PROTO_MAX_TEXT);
	}
	free(u);
	return squeezed_ms;
}

/* An o under 10,000 combining acutes at 1000 px, the marks too large to cache. */
static double marks(struct client *c)
{
	const double m[4] = {1, 0, 0, 1};
	size_t len = 1 + 2 * 10000;
	char *u = malloc(len);

	if (!u)
		return 0;
	u[0] = 'o';
	for (int i = 0; i < 10000; i++)
		memcpy(u + 1 + 2 * i, "\xcc\x81", 2);
	if (!c)
		marks_ms = layout_ms(1000, m, u, len);
	else {
		font_open(c, 1, PROTO_FONT_PATTERN, "DejaVu Sans");
		send_text(c, 1000, 100, 900, m, u, len);
	}
	free(u);
	return marks_ms;
}

/* 2,000 rounds of a font opened by pattern, by file, drawn with and closed. */
static double fonts_churn(struct client *c)
{
	for (uint32_t i = 0; i < 2000; i++) {
		font_open(c, 1 + i % 64, PROTO_FONT_PATTERN, i % 2 ? "DejaVu Sans" : "monospace");
		if (i % 16 == 0) {
			struct proto_text t = {.font = 1 + i % 64, .size = 12 + i % 50, .x = 10,
					       .y = 40, .m = {1, 0, 0, 1}, .len = 9};

			client_send(c, PROTO_TEXT, 0, &t, sizeof(t), "churning!", 9);
		}
		if (i % 3 == 0)
			client_send(c, PROTO_FONT_CLOSE, 0, &(struct proto_font_close){1 + i % 64}, 4,
				    NULL, 0);
	}
	return 0;
}

/*
 * Fonts past the memory limit: a layer that leaves about 6 MiB, then
 * DejaVu Sans under 64 ids (each about 1 MiB with the engine's), and a
 * sealed memfd of 64 MiB as a font.
 */
static double fonts_over_the_limit(struct client *c)
{
	size_t len = PROTO_MAX_FONT_BYTES;
	int fd = memfd_create("big-font", MFD_CLOEXEC | MFD_ALLOW_SEALING);
	struct proto_font_memfd m = {100, 0, 0, len};

	/* 64 MiB less 1.25 MiB of buffers less 8 bytes a pixel: 6 MiB left */
	client_layer(c, 0, 0, 2048, 3600, 1, false);
	for (uint32_t id = 1; id <= 64; id++)
		font_open(c, id, PROTO_FONT_PATTERN, "DejaVu Sans");
	if (fd >= 0 && ftruncate(fd, (off_t)len) == 0 &&
	    fcntl(fd, F_ADD_SEALS, F_SEAL_SHRINK | F_SEAL_WRITE) == 0)
		client_send_fds(c, PROTO_FONT_MEMFD, &m, sizeof(m), &fd, 1);
	if (fd >= 0)
		close(fd);
	return 0;
}

/* One attack: the watch beside it, a new client during it, the answer after it. */
static void attack(const char *what, double (*send_attack)(struct client *c))
{
	struct client *c = client_open(&d);
	struct watch w;
	double t0, extra;

	CHECK(c != NULL, "%s: attacker not welcomed", what);
	if (!c || watch_start(&w, &d) < 0) {
		client_close(c);
		return;
	}
	t0 = attack_now_ms();
	extra = 1.5 * send_attack(c);
	usleep(50000);
	welcome_prompt(&d, what, extra);
	answered(c, what);
	printf("# %s: sent and answered in %.0f ms, allowed %.1f ms more for one layout\n", what,
	       attack_now_ms() - t0, extra);
	watch_check(&w, what, extra);
	client_close(c);
	memory_returned(&d, idle_rss_kb, what);
}

static void big_texts_keep_others_prompt(void)
{
	const char *w = getenv("RASTERD_WRAPPER");

	/* under valgrind five 64 KiB layouts take seconds, timed here without it */
	if (w && *w) {
		printf("# skipped under a wrapper: its layouts are far slower than this process's\n");
		return;
	}
	attack("64 KiB at 4000 px turned, 4 times", big_rotated);
	attack("64 KiB at 4000 px squeezed on the screen", big_squeezed);
}

static void ten_thousand_marks_keep_others_prompt(void)
{
	attack("10,000 marks at 1000 px", marks);
}

static void many_fonts_opened_and_closed(void)
{
	attack("2,000 fonts opened and closed", fonts_churn);
}

static void fonts_over_the_memory_limit_are_refused(void)
{
	struct client *c = client_open(&d);
	struct attack_answer a;

	attack("fonts past the memory limit", fonts_over_the_limit);
	/* the refusals are LIMITs naming the memory limit */
	if (!c)
		return;
	fonts_over_the_limit(c);
	CHECK(attack_answered(c, ANSWER_MS, &a) == 0 && a.errors > 0 &&
		      a.first_code == PROTO_ERR_LIMIT && strstr(a.first_text, "memory limit"),
	      "fonts past the limit: %u errors, the first %s \"%s\"", a.errors,
	      proto_error_name(a.first_code), a.first_text);
	client_close(c);
	memory_returned(&d, idle_rss_kb, "fonts past the memory limit, again");
}

/*
 * A megabyte of text: TEXTs and TEXT_MEASUREs as large as a message may
 * be (1 MiB, 16 times PROTO_MAX_TEXT), eight of each: each refused LIMIT
 * by its length before anything is shaped.
 */
#define MEGABYTE_TEXTS 8
static double megabyte(struct client *c)
{
	size_t len = PROTO_MAX_MESSAGE - sizeof(struct proto_header) - sizeof(struct proto_text);
	const double m[4] = {1, 0, 0, 1};
	char *u = c ? ascii(len) : NULL;

	for (int i = 0; u && i < MEGABYTE_TEXTS; i++) {
		struct proto_text t = {.font = 1, .size = 12, .x = 10, .y = 100, .m = {1, 0, 0, 1},
				       .token = 1, .len = (uint32_t)len};

		send_text(c, 12, 10, 100, m, u, len);
		client_send(c, PROTO_TEXT_MEASURE, 0, &t, sizeof(t), u, len);
	}
	free(u);
	return 0;
}

static void megabyte_texts_are_refused_at_once(void)
{
	struct client *c = client_open(&d);
	struct attack_answer a;

	attack("1 MiB texts and measures, 8 of each", megabyte);
	if (!c)
		return;
	megabyte(c);
	CHECK(attack_answered(c, ANSWER_MS, &a) == 0 && a.errors == 2 * MEGABYTE_TEXTS &&
		      a.first_code == PROTO_ERR_LIMIT,
	      "1 MiB texts: %u errors, the first %s \"%s\"", a.errors,
	      proto_error_name(a.first_code), a.first_text);
	client_close(c);
}

static void sigterm_during_a_long_text_ends_promptly(void)
{
	const char *const args[] = {NULL};
	struct daemon d2;
	struct client *c;
	double t0, ms, extra;
	int status;

	if (daemon_start(&d2, "800x480", args) < 0) {
		CHECK(0, "second daemon_start");
		return;
	}
	c = client_open(&d2);
	CHECK(c != NULL, "attacker not welcomed");
	extra = c ? 1.5 * marks(c) : 0;
	usleep(300000);
	t0 = attack_now_ms();
	status = daemon_stop(&d2);
	ms = attack_now_ms() - t0;
	printf("# SIGTERM during 10,000 marks: exit %d in %.1f ms (allowed %.1f ms more)\n",
	       status, ms, extra);
	CHECK(status == 0, "exit status %d", status);
	CHECK_TIME(ms <= attack_scaled(SIGTERM_MS + extra),
		   "SIGTERM -> exit took %.1f ms > %.0f ms", ms, attack_scaled(SIGTERM_MS + extra));
	client_close(c);
}

/*
 * This process's engine and font (for layout_ms), and the daemon's idle
 * RSS once a client has drawn a line of text: fontconfig's configuration
 * loaded, which stays; the glyph cache may grow by its bound on top.
 */
static bool warm_up(void)
{
	struct client *c = client_open(&d);
	const double m[4] = {1, 0, 0, 1};
	const char *why = NULL;
	char *path = NULL;
	uint32_t index = 0;
	struct stat st;
	uint8_t *b = NULL;
	int fd, err = 0;

	engine = text_engine_create(TEXT_CACHE_DEFAULT);
	if (!engine || text_font_match(engine, "DejaVu Sans", &path, &index, &why) < 0)
		return false;
	fd = open(path, O_RDONLY | O_CLOEXEC);
	free(path);
	if (fd >= 0 && fstat(fd, &st) == 0 && (b = malloc((size_t)st.st_size)) &&
	    read(fd, b, (size_t)st.st_size) == st.st_size)
		sans = text_font_open(engine, b, (size_t)st.st_size, index, free, b, &err, &why);
	if (!sans)
		free(b);
	if (fd >= 0)
		close(fd);
	if (!c || !sans)
		return false;
	big_rotated(NULL);
	big_squeezed(NULL);
	marks(NULL);
	printf("# one layout here: 64 KiB turned %.1f ms, squeezed %.1f ms, 10,000 marks %.1f ms\n",
	       rotated_ms, squeezed_ms, marks_ms);
	font_open(c, 1, PROTO_FONT_PATTERN, "DejaVu Sans");
	send_text(c, 20, 10, 40, m, "warm", 4);
	client_sync(c);
	client_close(c);
	usleep(200000);
	idle_rss_kb = proc_rss_kb(d.pid) + (long)(TEXT_CACHE_DEFAULT >> 10);
	return true;
}

int main(void)
{
	const char *const extra[] = {NULL};

	signal(SIGPIPE, SIG_IGN);
	if (daemon_start(&d, "800x480", extra) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	if (!warm_up()) {
		printf("not ok - warm_up (engine, font or daemon)\n");
		return 1;
	}
	RUN(big_texts_keep_others_prompt);
	RUN(ten_thousand_marks_keep_others_prompt);
	RUN(many_fonts_opened_and_closed);
	RUN(fonts_over_the_memory_limit_are_refused);
	RUN(megabyte_texts_are_refused_at_once);
	RUN(sigterm_during_a_long_text_ends_promptly);
	CHECK(daemon_stop(&d) == 0, "daemon exits cleanly");
	text_font_destroy(sans);
	text_engine_destroy(engine);
	return check_done();
}
