/* SPDX-License-Identifier: MIT */
/*
 * The panel through the real daemon on the mem backend, raw protocol: a
 * temporary directory standing for a sysfs backlight (brightness,
 * max_brightness, bl_power) read back after SET_BRIGHTNESS, BLANK and the
 * exit; the mem header's blanked flag; POWER events to subscribers only,
 * and a subscriber that reads nothing neither growing the daemon nor
 * losing its connection or the latest state; ERROR STATE without a
 * backlight; the idle timeout blanking after about a second and a frame
 * waking it; a missing GPIO chip named at start-up; bad option values
 * refused with a message.
 */
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "harness.h"

#define MAX_BRIGHTNESS 255u

/* A directory laid out like /sys/class/backlight/NAME. */
struct sysfs_dir {
	char path[64];
};

static void put(const struct sysfs_dir *s, const char *name, const char *text)
{
	char file[128];
	FILE *f;

	snprintf(file, sizeof(file), "%s/%s", s->path, name);
	f = fopen(file, "w");
	if (f) {
		fputs(text, f);
		fclose(f);
	}
}

/* The number in a file of the directory, -1 when it cannot be read. */
static long get(const struct sysfs_dir *s, const char *name)
{
	char file[128], buf[32] = "";
	FILE *f;

	snprintf(file, sizeof(file), "%s/%s", s->path, name);
	f = fopen(file, "r");
	if (!f)
		return -1;
	if (!fgets(buf, sizeof(buf), f))
		buf[0] = '\0';
	fclose(f);
	return buf[0] ? strtol(buf, NULL, 10) : -1;
}

static int sysfs_make(struct sysfs_dir *s, bool bl_power)
{
	snprintf(s->path, sizeof(s->path), "/tmp/rasterd-bl-XXXXXX");
	if (!mkdtemp(s->path))
		return -1;
	put(s, "max_brightness", "255\n");
	put(s, "brightness", "200\n");
	if (bl_power)
		put(s, "bl_power", "0\n");
	return 0;
}

static void sysfs_remove(struct sysfs_dir *s)
{
	static const char *const names[] = {"max_brightness", "brightness", "bl_power"};
	char file[128];

	for (size_t i = 0; i < 3; i++) {
		snprintf(file, sizeof(file), "%s/%s", s->path, names[i]);
		unlink(file);
	}
	rmdir(s->path);
}

/* Poll the file until it holds want (the daemon writes it after some event): true when it did. */
static bool await_value(const struct sysfs_dir *s, const char *name, long want)
{
	for (int i = 0; i < HARNESS_TIMEOUT_MS / 10; i++) {
		if (get(s, name) == want)
			return true;
		usleep(10000);
	}
	return false;
}

static uint32_t send_u32(struct client *c, uint16_t opcode, uint32_t v)
{
	return client_send(c, opcode, 0, &v, sizeof(v), NULL, 0);
}

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec / 1e9;
}

/* Percent to sysfs brightness as the daemon documents it: rounded, at least 1. */
static long expected_value(unsigned percent)
{
	long v = lround(percent * (double)MAX_BRIGHTNESS / 100.0);

	return v < 1 ? 1 : v;
}

static void brightness_blank_and_exit_reach_sysfs_and_mem(void)
{
	static const unsigned percents[] = {40, 0, 1, 50, 99, 100, 7};
	struct sysfs_dir s;
	struct daemon d;
	struct client *c;
	struct answer a;

	CHECK(sysfs_make(&s, true) == 0, "temp dir");
	CHECK(daemon_start(&d, "32x32", (const char *[]){"--backlight", s.path, NULL}) == 0,
	      "daemon");
	c = client_open(&d);
	CHECK(c, "connect");
	if (!c)
		goto out;
	CHECK(c->welcome.caps & PROTO_CAPS_PANEL, "WELCOME caps %#x lack PANEL", c->welcome.caps);
	/* the first frame is on screen: the backlight was turned on for it */
	CHECK(await_value(&s, "bl_power", 0), "bl_power after the first frame: %ld",
	      get(&s, "bl_power"));
	for (size_t i = 0; i < sizeof(percents) / sizeof(percents[0]); i++) {
		send_u32(c, PROTO_SET_BRIGHTNESS, percents[i]);
		a = client_answer(c);
		CHECK(a.synced && a.errors == 0, "SET_BRIGHTNESS %u: %d errors (%s)", percents[i],
		      a.errors, a.text);
		CHECK(get(&s, "brightness") == expected_value(percents[i]),
		      "SET_BRIGHTNESS %u wrote %ld, want %ld", percents[i], get(&s, "brightness"),
		      expected_value(percents[i]));
	}
	CHECK(daemon_blanked(&d) == 0, "blanked at start: %ld", daemon_blanked(&d));
	send_u32(c, PROTO_BLANK, 1);
	a = client_answer(c);
	CHECK(a.synced && a.errors == 0, "BLANK: %s", a.text);
	CHECK(daemon_blanked(&d) == 1, "mem header blanked %ld after BLANK", daemon_blanked(&d));
	CHECK(get(&s, "bl_power") == 4, "bl_power %ld after BLANK", get(&s, "bl_power"));
	/* frames go on while blanked, the backlight stays off */
	client_clear(c, 0xff102030);
	CHECK(client_present_wait(c) > 0, "present while blanked");
	CHECK(get(&s, "bl_power") == 4, "bl_power %ld after a frame while blanked",
	      get(&s, "bl_power"));
	send_u32(c, PROTO_BLANK, 0);
	a = client_answer(c);
	CHECK(a.synced && a.errors == 0, "UNBLANK: %s", a.text);
	CHECK(daemon_blanked(&d) == 0, "mem header blanked %ld after UNBLANK", daemon_blanked(&d));
	/* no client presents: the daemon presents a frame itself so that the light comes back */
	CHECK(await_value(&s, "bl_power", 0), "bl_power %ld after UNBLANK", get(&s, "bl_power"));
	CHECK(get(&s, "brightness") == expected_value(7), "brightness %ld after UNBLANK",
	      get(&s, "brightness"));
	client_close(c);
	CHECK(daemon_signal_wait(&d, SIGTERM) == 0, "exit");
	CHECK(get(&s, "bl_power") == 4, "bl_power %ld after SIGTERM", get(&s, "bl_power"));
	daemon_cleanup(&d);
out:
	sysfs_remove(&s);
}

/* Without bl_power, dark is brightness 0 and light the brightness last set. */
static void backlight_without_bl_power_is_dimmed_to_zero(void)
{
	struct sysfs_dir s;
	struct daemon d;
	struct client *c;

	CHECK(sysfs_make(&s, false) == 0, "temp dir");
	CHECK(daemon_start(&d, "32x32", (const char *[]){"--backlight", s.path, NULL}) == 0,
	      "daemon");
	c = client_open(&d);
	CHECK(c, "connect");
	if (c) {
		CHECK(await_value(&s, "brightness", 200), "brightness after the first frame: %ld",
		      get(&s, "brightness"));
		send_u32(c, PROTO_BLANK, 1);
		CHECK(client_answer(c).errors == 0, "BLANK");
		CHECK(get(&s, "brightness") == 0, "brightness %ld when blanked",
		      get(&s, "brightness"));
		send_u32(c, PROTO_SET_BRIGHTNESS, 60);
		CHECK(client_answer(c).errors == 0, "SET_BRIGHTNESS while blanked");
		CHECK(get(&s, "brightness") == 0, "blanked backlight lit by SET_BRIGHTNESS: %ld",
		      get(&s, "brightness"));
		send_u32(c, PROTO_BLANK, 0);
		CHECK(client_answer(c).errors == 0, "UNBLANK");
		CHECK(await_value(&s, "brightness", expected_value(60)),
		      "brightness %ld after UNBLANK", get(&s, "brightness"));
	}
	client_close(c);
	CHECK(daemon_stop(&d) == 0, "exit");
	sysfs_remove(&s);
}

/* Whether a POWER event comes to c before the SYNC_DONE of a SYNC sent now. */
static bool power_before_sync(struct client *c)
{
	struct proto_sync sync = {77};
	struct proto_event ev;
	bool power = false;

	client_send(c, PROTO_SYNC, 0, &sync, sizeof(sync), NULL, 0);
	while (client_next_event(c, &ev, HARNESS_TIMEOUT_MS) == 1 && ev.opcode != PROTO_SYNC_DONE)
		power |= ev.opcode == PROTO_POWER;
	return power;
}

static void power_events_reach_subscribers_only(void)
{
	struct sysfs_dir s;
	struct daemon d;
	struct client *sub, *input_only, *none, *actor;
	struct proto_event ev;

	CHECK(sysfs_make(&s, true) == 0, "temp dir");
	CHECK(daemon_start(&d, "32x32", (const char *[]){"--backlight", s.path, NULL}) == 0,
	      "daemon");
	sub = client_open(&d);
	input_only = client_open(&d);
	none = client_open(&d);
	actor = client_open(&d);
	CHECK(sub && input_only && none && actor, "connect");
	if (!sub || !input_only || !none || !actor)
		goto out;
	send_u32(sub, PROTO_SUBSCRIBE, PROTO_SUBSCRIBE_POWER);
	send_u32(input_only, PROTO_SUBSCRIBE, PROTO_SUBSCRIBE_INPUT);
	CHECK(client_answer(sub).errors == 0 && client_answer(input_only).errors == 0, "SUBSCRIBE");
	send_u32(actor, PROTO_SET_BRIGHTNESS, 40);
	CHECK(client_answer(actor).errors == 0, "SET_BRIGHTNESS");
	CHECK(client_wait(sub, PROTO_POWER, &ev, HARNESS_TIMEOUT_MS) == 1,
	      "no POWER to the subscriber");
	CHECK(ev.u.power.blanked == 0 && ev.u.power.brightness == 40 &&
		      ev.u.power.reason == PROTO_POWER_REQUEST,
	      "POWER {%u, %u, %u}", ev.u.power.blanked, ev.u.power.brightness, ev.u.power.reason);
	send_u32(actor, PROTO_BLANK, 1);
	CHECK(client_answer(actor).errors == 0, "BLANK");
	CHECK(client_wait(sub, PROTO_POWER, &ev, HARNESS_TIMEOUT_MS) == 1, "no POWER after BLANK");
	CHECK(ev.u.power.blanked == 1 && ev.u.power.brightness == 40, "POWER after BLANK {%u, %u}",
	      ev.u.power.blanked, ev.u.power.brightness);
	/* everything owed to the others went out with the subscriber's events */
	CHECK(!power_before_sync(none), "POWER reached a connection that did not subscribe");
	CHECK(!power_before_sync(input_only), "POWER reached an INPUT-only subscriber");
	CHECK(!power_before_sync(actor), "POWER reached the requester, not subscribed");
	/* SUBSCRIBE 0 ends it */
	send_u32(sub, PROTO_SUBSCRIBE, 0);
	CHECK(client_answer(sub).errors == 0, "SUBSCRIBE 0");
	send_u32(actor, PROTO_BLANK, 0);
	CHECK(client_answer(actor).errors == 0, "UNBLANK");
	CHECK(!power_before_sync(sub), "POWER after SUBSCRIBE 0");
out:
	client_close(sub);
	client_close(input_only);
	client_close(none);
	client_close(actor);
	CHECK(daemon_stop(&d) == 0, "exit");
	sysfs_remove(&s);
}

static long rss_kib(pid_t pid)
{
	char file[64], line[128];
	long kib = -1;
	FILE *f;

	snprintf(file, sizeof(file), "/proc/%d/status", (int)pid);
	f = fopen(file, "r");
	while (f && fgets(line, sizeof(line), f)) {
		if (strncmp(line, "VmRSS:", 6) == 0)
			kib = strtol(line + 6, NULL, 10);
	}
	if (f)
		fclose(f);
	return kib;
}

/*
 * A subscriber that reads nothing while 20,000 changes are made: the
 * daemon's memory stays put, the subscriber keeps its connection, and
 * what it reads at last ends with the latest state.
 */
static void slow_subscriber_is_bounded_and_sees_the_latest(void)
{
	enum { CHANGES = 20000 };
	struct sysfs_dir s;
	struct daemon d;
	struct client *sub, *actor;
	struct proto_event ev;
	long before, after;
	uint32_t last = 0;
	int got = 0;

	CHECK(sysfs_make(&s, true) == 0, "temp dir");
	CHECK(daemon_start(&d, "32x32", (const char *[]){"--backlight", s.path, NULL}) == 0,
	      "daemon");
	sub = client_open(&d);
	actor = client_open(&d);
	CHECK(sub && actor, "connect");
	if (!sub || !actor)
		goto out;
	send_u32(sub, PROTO_SUBSCRIBE, PROTO_SUBSCRIBE_ALL);
	CHECK(client_answer(sub).errors == 0, "SUBSCRIBE");
	CHECK(client_answer(actor).errors == 0, "warm up");
	before = rss_kib(d.pid);
	for (int i = 0; i < CHANGES; i++) {
		send_u32(actor, PROTO_SET_BRIGHTNESS, (uint32_t)(i % 100));
		if (i % 1000 == 999)
			CHECK(client_answer(actor).errors == 0, "SET_BRIGHTNESS");
	}
	send_u32(actor, PROTO_SET_BRIGHTNESS, 63);
	CHECK(client_answer(actor).errors == 0, "last SET_BRIGHTNESS");
	after = rss_kib(d.pid);
	CHECK(after - before < 1024, "daemon grew from %ld to %ld KiB", before, after);
	while (client_next_event(sub, &ev, 500) == 1) {
		if (ev.opcode == PROTO_POWER) {
			last = ev.u.power.brightness;
			got++;
		}
	}
	CHECK(got > 0 && got < CHANGES, "the subscriber read %d of %d events", got, CHANGES);
	CHECK(last == 63, "the last event read says %u, the latest state is 63", last);
	printf("# slow subscriber: RSS %ld -> %ld KiB, read %d of %d POWER events\n", before, after,
	       got, CHANGES + 1);
out:
	client_close(sub);
	client_close(actor);
	CHECK(daemon_stop(&d) == 0, "exit");
	sysfs_remove(&s);
}

static void set_brightness_without_backlight_is_state(void)
{
	struct daemon d;
	struct client *c;
	struct answer a;

	CHECK(daemon_start(&d, "32x32", NULL) == 0, "daemon");
	c = client_open(&d);
	CHECK(c, "connect");
	if (c) {
		uint32_t req = send_u32(c, PROTO_SET_BRIGHTNESS, 50);

		a = client_answer(c);
		CHECK(a.errors == 1 && a.code == PROTO_ERR_STATE && a.request == req,
		      "SET_BRIGHTNESS without a backlight: %d errors, code %u", a.errors, a.code);
		CHECK(text_names(a.text, "set_brightness"), "refusal names it: %s", a.text);
		/* the mem backend can blank, with no backlight at all */
		send_u32(c, PROTO_BLANK, 1);
		a = client_answer(c);
		CHECK(a.errors == 0, "BLANK on mem: %s", a.text);
		CHECK(daemon_blanked(&d) == 1, "blanked %ld", daemon_blanked(&d));
		/* a bad value is refused by proto, BAD_VALUE, and changes nothing */
		send_u32(c, PROTO_BLANK, 2);
		a = client_answer(c);
		CHECK(a.errors == 1 && a.code == PROTO_ERR_BAD_VALUE, "BLANK 2: code %u", a.code);
		CHECK(daemon_blanked(&d) == 1, "blanked %ld after a bad BLANK", daemon_blanked(&d));
	}
	client_close(c);
	CHECK(daemon_stop(&d) == 0, "exit");
}

static void idle_timeout_blanks_and_a_frame_wakes(void)
{
	struct sysfs_dir s;
	struct daemon d;
	struct client *c;
	struct proto_event ev;
	double t0, took;

	CHECK(sysfs_make(&s, true) == 0, "temp dir");
	CHECK(daemon_start(&d, "32x32",
			   (const char *[]){"--backlight", s.path, "--idle-timeout", "1", NULL}) ==
		      0,
	      "daemon");
	c = client_open(&d);
	CHECK(c, "connect");
	if (!c)
		goto out;
	send_u32(c, PROTO_SUBSCRIBE, PROTO_SUBSCRIBE_POWER);
	client_clear(c, 0xff808080);
	CHECK(client_present_wait(c) > 0, "present");
	t0 = now_s();
	CHECK(client_wait(c, PROTO_POWER, &ev, HARNESS_TIMEOUT_MS) == 1, "no POWER after idling");
	took = now_s() - t0;
	CHECK(ev.u.power.blanked == 1 && ev.u.power.reason == PROTO_POWER_IDLE,
	      "POWER {blanked %u, reason %u}", ev.u.power.blanked, ev.u.power.reason);
	/* under valgrind the start is slower, not the timer */
	CHECK(took > 0.9 && took < 2.0, "blanked %.3f s after the last frame, want about 1", took);
	printf("# idle blank %.3f s after the last frame (--idle-timeout 1)\n", took);
	CHECK(daemon_blanked(&d) == 1 && get(&s, "bl_power") == 4, "blanked %ld, bl_power %ld",
	      daemon_blanked(&d), get(&s, "bl_power"));
	client_clear(c, 0xff404040);
	CHECK(client_present_wait(c) > 0, "present to wake");
	CHECK(client_wait(c, PROTO_POWER, &ev, HARNESS_TIMEOUT_MS) == 1, "no POWER on waking");
	CHECK(ev.u.power.blanked == 0 && ev.u.power.reason == PROTO_POWER_WAKE,
	      "POWER {blanked %u, reason %u}", ev.u.power.blanked, ev.u.power.reason);
	CHECK(daemon_blanked(&d) == 0, "blanked %ld after the frame", daemon_blanked(&d));
	CHECK(await_value(&s, "bl_power", 0), "bl_power %ld after waking", get(&s, "bl_power"));
out:
	client_close(c);
	CHECK(daemon_stop(&d) == 0, "exit");
	sysfs_remove(&s);
}

/* Run rasterd with args (and a socket and mem file of d): exit status, output in out. */
static int run(const struct daemon *d, const char *const *args, char *out, size_t cap)
{
	const char *argv[31] = {"--socket", d->socket, "--mem-file", d->mem};
	int n = 4;

	for (int i = 0; args[i] && n < 30; i++)
		argv[n++] = args[i];
	return rasterd_run(argv, NULL, out, cap);
}

static char out[8192];

static struct daemon scratch_paths(void)
{
	struct daemon d = {0};

	snprintf(d.dir, sizeof(d.dir), "/tmp/rasterd-test-XXXXXX");
	if (mkdtemp(d.dir)) {
		snprintf(d.socket, sizeof(d.socket), "%s/sock", d.dir);
		snprintf(d.mem, sizeof(d.mem), "%s/fb", d.dir);
	}
	return d;
}

static void missing_chip_is_a_named_start_up_error(void)
{
	struct daemon d = scratch_paths();
	int status = run(&d, (const char *[]){"--gpio-backlight", "gpiochip99:3", NULL}, out,
			 sizeof(out));

	/* a build without libgpiod refuses the option itself, naming the library */
	if (status == 2 && strstr(out, "libgpiod")) {
		printf("# built without libgpiod: %s", out);
	} else {
		CHECK(status == 1, "missing chip: status %d", status);
		CHECK(strstr(out, "gpiochip99"), "the chip is not named: %s", out);
	}
	CHECK(access(d.socket, F_OK) != 0, "socket left behind");
	status = run(&d, (const char *[]){"--backlight", "/nonexistent-backlight", NULL}, out,
		     sizeof(out));
	CHECK(status == 1, "missing backlight: status %d", status);
	CHECK(strstr(out, "/nonexistent-backlight"), "the backlight is not named: %s", out);
	daemon_cleanup(&d);
}

static void bad_option_values_are_refused(void)
{
	static const char *const cases[][4] = {
		{"--gpio-backlight", "gpiochip0", "--gpio-backlight"},
		{"--gpio-backlight", "gpiochip0:", "--gpio-backlight"},
		{"--gpio-backlight", ":3", "--gpio-backlight"},
		{"--gpio-backlight", "gpiochip0:3:active-high", "--gpio-backlight"},
		{"--gpio-backlight", "gpiochip0:3:5", "--gpio-backlight"},
		{"--gpio-backlight", "gpiochip0:65536", "--gpio-backlight"},
		{"--gpio-reset", "gpiochip0:3:1001", "--gpio-reset"},
		{"--gpio-reset", "gpiochip0:3:0", "--gpio-reset"},
		{"--gpio-reset", "gpiochip0:3:10:active-low", "--gpio-reset"},
		{"--gpio-button", "gpiochip0:3", "--gpio-button"},
		{"--gpio-button", "bad name=gpiochip0:3", "--gpio-button"},
		{"--gpio-button", "abcdefghijklmnop=gpiochip0:3", "--gpio-button"},
		{"--gpio-button", "=gpiochip0:3", "--gpio-button"},
		{"--debounce-ms", "1001", "--debounce-ms"},
		{"--debounce-ms", "-1", "--debounce-ms"},
		{"--idle-timeout", "86401", "--idle-timeout"},
		{"--idle-timeout", "1s", "--idle-timeout"},
		{"--backlight", "", "--backlight"},
	};
	struct daemon d = scratch_paths();

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		int status =
			run(&d, (const char *[]){cases[i][0], cases[i][1], NULL}, out, sizeof(out));

		CHECK(status == 2, "%s '%s': status %d", cases[i][0], cases[i][1], status);
		CHECK(strstr(out, cases[i][2]), "%s '%s': message does not name it: %s",
		      cases[i][0], cases[i][1], out);
	}
	daemon_cleanup(&d);
}

static void too_many_and_twice_given_lines_are_refused(void)
{
	const char *nine[32];
	char names[9][16];
	struct daemon d = scratch_paths();
	int n = 0, status;

	for (int i = 0; i < 9; i++) {
		snprintf(names[i], sizeof(names[i]), "b%d=gpiochip0:%d", i, i);
		nine[n++] = "--gpio-button";
		nine[n++] = names[i];
	}
	nine[n] = NULL;
	status = run(&d, nine, out, sizeof(out));
	CHECK(status == 2 && (strstr(out, "at most 8") || strstr(out, "libgpiod")),
	      "nine buttons: status %d: %s", status, out);
	status = run(&d,
		     (const char *[]){"--gpio-button", "ok=gpiochip0:1", "--gpio-button",
				      "ok=gpiochip0:2", NULL},
		     out, sizeof(out));
	CHECK(status == 2 && (strstr(out, "'ok'") || strstr(out, "libgpiod")),
	      "two buttons named ok: status %d: %s", status, out);
	status = run(&d,
		     (const char *[]){"--gpio-backlight", "gpiochip0:1", "--gpio-backlight",
				      "gpiochip0:2", NULL},
		     out, sizeof(out));
	CHECK(status == 2 && (strstr(out, "twice") || strstr(out, "libgpiod")),
	      "two backlight lines: status %d: %s", status, out);
	status = run(&d, (const char *[]){"--help", NULL}, out, sizeof(out));
	CHECK(status == 0 && strstr(out, "--gpio-button NAME=CHIP:LINE[:active-low]") &&
		      strstr(out, "--gpio-reset CHIP:LINE[:active-low][:MS]") &&
		      strstr(out, "--idle-timeout") && strstr(out, "--backlight NAME|PATH") &&
		      strstr(out, "--debounce-ms"),
	      "--help lacks the panel's options: %s", out);
	daemon_cleanup(&d);
}

int main(void)
{
	RUN(brightness_blank_and_exit_reach_sysfs_and_mem);
	RUN(backlight_without_bl_power_is_dimmed_to_zero);
	RUN(power_events_reach_subscribers_only);
	RUN(slow_subscriber_is_bounded_and_sees_the_latest);
	RUN(set_brightness_without_backlight_is_state);
	RUN(idle_timeout_blanks_and_a_frame_wakes);
	RUN(missing_chip_is_a_named_start_up_error);
	RUN(bad_option_values_are_refused);
	RUN(too_many_and_twice_given_lines_are_refused);
	return check_done();
}
