// SPDX-License-Identifier: MIT
/*
 * librasterd's and rasterctl's panel calls against the real daemon on the
 * mem backend, with a temporary directory standing for a sysfs backlight
 * (--backlight PATH: brightness, max_brightness): rd_set_brightness
 * writes the percent as the daemon documents the scale (rounded, at least
 * 1) and rd_blank sets and clears the mem header's blanked flag; a
 * subscriber to POWER receives one event per change, in order, with the
 * state after it and the reason (request, idle, wake: the idle timeout
 * blanks and a frame wakes), while connections that did not subscribe to
 * POWER receive none (the library would fail them with -EPROTO); without
 * a backlight rd_set_brightness is refused RD_REFUSED_STATE (-EBADFD).
 * rasterctl: `events 2` through a pipe prints each POWER line as it comes
 * (the first is read before the second change is made) and exits 0 after
 * two; `events` ends with status 0 on SIGINT and SIGTERM; `brightness`,
 * `blank`, `unblank` and the same scene commands reach sysfs and the mem
 * header; brightness 101 is refused naming 0 .. 100, and a refusal by a
 * daemon without a backlight is reported with status 1.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "harness.h"
#include "rasterd.h"

#define MAX_BRIGHTNESS 255u

static char backlight[64]; /* the fake sysfs backlight directory */

static void put(const char *name, const char *text)
{
	char file[128];
	FILE *f;

	snprintf(file, sizeof(file), "%s/%s", backlight, name);
	f = fopen(file, "w");
	if (f) {
		fputs(text, f);
		fclose(f);
	}
}

/* The number in a file of the backlight directory, -1 when it cannot be read. */
static long get(const char *name)
{
	char file[128], buf[32] = "";
	FILE *f;

	snprintf(file, sizeof(file), "%s/%s", backlight, name);
	f = fopen(file, "r");
	if (!f)
		return -1;
	if (!fgets(buf, sizeof(buf), f))
		buf[0] = '\0';
	fclose(f);
	return buf[0] ? strtol(buf, NULL, 10) : -1;
}

static void remove_backlight(void)
{
	static const char *const names[] = {"brightness", "max_brightness"};
	char file[128];

	for (size_t i = 0; i < 2; i++) {
		snprintf(file, sizeof(file), "%s/%s", backlight, names[i]);
		unlink(file);
	}
	rmdir(backlight);
}

/* The value the daemon's README gives for percent of MAX_BRIGHTNESS: rounded, at least 1. */
static long value_of(unsigned percent)
{
	long v = ((long)percent * MAX_BRIGHTNESS + 50) / 100;

	return v < 1 ? 1 : v;
}

static int start(struct daemon *d, bool with_backlight, const char *idle)
{
	const char *extra[5] = {NULL};
	int n = 0;

	if (with_backlight) {
		put("max_brightness", "255\n");
		put("brightness", "200\n");
		extra[n++] = "--backlight";
		extra[n++] = backlight;
	}
	if (idle) {
		extra[n++] = "--idle-timeout";
		extra[n++] = idle;
	}
	return daemon_start(d, "32x32", extra);
}

static struct rd_conn *open_conn(const struct daemon *d)
{
	struct rd_conn *c = NULL;

	CHECK(rd_connect(d->socket, &c) == 0, "connect");
	return c;
}

static int64_t now_ms(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (int64_t)t.tv_sec * 1000 + t.tv_nsec / 1000000;
}

/* Dispatch until a POWER event is queued or time is up: 1 and *pw, 0, or a fatal error. */
static int next_power(struct rd_conn *c, struct rd_power *pw, int timeout_ms)
{
	struct pollfd p = {.fd = rd_fd(c), .events = POLLIN};
	int64_t end = now_ms() + timeout_ms;
	int ret;

	while ((ret = rd_next_power(c, pw)) == 0 && now_ms() < end) {
		poll(&p, 1, 50);
		ret = rd_dispatch(c);
		if (ret < 0)
			return ret;
	}
	return ret;
}

static bool power_is(const struct rd_power *pw, bool blanked, int32_t brightness,
		     enum rd_power_reason reason)
{
	return pw->blanked == blanked && pw->brightness == brightness && pw->reason == reason;
}

static void power_events_follow_blank_and_brightness(void)
{
	static const unsigned percents[] = {40, 0, 1, 50, 99, 100, 7};
	struct daemon d;
	struct rd_conn *a, *b, *none;
	struct rd_power pw;
	struct rd_input in;
	uint64_t seq = 0;
	int good = 0;

	if (start(&d, true, NULL) < 0) {
		CHECK(0, "daemon_start");
		return;
	}
	a = open_conn(&d);
	b = open_conn(&d);
	none = open_conn(&d);
	if (!a || !b || !none)
		goto out;
	CHECK(rd_info(a)->caps & RD_CAPS_PANEL, "caps 0x%x without panel", rd_info(a)->caps);
	CHECK(rd_subscribe(a, RD_EVENT_ALL) == 0 && rd_sync(a, NULL) == 0, "a subscribes to all");
	CHECK(rd_subscribe(b, RD_EVENT_INPUT) == 0 && rd_sync(b, NULL) == 0, "b to inputs");
	for (size_t i = 0; i < sizeof(percents) / sizeof(percents[0]); i++) {
		bool ok = rd_set_brightness(a, percents[i]) == 0 && rd_sync(a, NULL) == 0;

		ok = ok && get("brightness") == value_of(percents[i]);
		ok = ok && next_power(a, &pw, HARNESS_TIMEOUT_MS) == 1 && pw.seq > seq &&
		     power_is(&pw, false, (int32_t)percents[i], RD_POWER_REQUEST);
		seq = pw.seq;
		good += ok;
		CHECK(ok, "brightness %u: file %ld, event {%d, %d, %d}", percents[i],
		      get("brightness"), pw.blanked, pw.brightness, pw.reason);
	}
	CHECK(good == 7, "%d of 7 brightnesses", good);
	CHECK(rd_blank(a, true) == 0 && rd_sync(a, NULL) == 0 && daemon_blanked(&d) == 1,
	      "blank: header blanked %ld", daemon_blanked(&d));
	CHECK(next_power(a, &pw, HARNESS_TIMEOUT_MS) == 1 &&
		      power_is(&pw, true, 7, RD_POWER_REQUEST),
	      "after blank {%d, %d, %d}", pw.blanked, pw.brightness, pw.reason);
	/* another connection unblanks: the subscriber hears it too */
	CHECK(rd_blank(none, false) == 0 && rd_sync(none, NULL) == 0 && daemon_blanked(&d) == 0,
	      "unblank: header blanked %ld", daemon_blanked(&d));
	CHECK(next_power(a, &pw, HARNESS_TIMEOUT_MS) == 1 &&
		      power_is(&pw, false, 7, RD_POWER_REQUEST),
	      "after unblank {%d, %d, %d}", pw.blanked, pw.brightness, pw.reason);
	CHECK(next_power(a, &pw, 200) == 0, "an event more than the changes");
	/* a POWER event to b or none would be unasked for: -EPROTO */
	CHECK(rd_sync(b, NULL) == 0 && rd_dispatch(b) >= 0 && rd_next_power(b, &pw) == 0 &&
		      rd_next_input(b, &in) == 0,
	      "b got a POWER event");
	CHECK(rd_sync(none, NULL) == 0 && rd_dispatch(none) >= 0, "an unsubscribed client got one");
	CHECK(rd_events_dropped(a, RD_EVENT_ALL) == 0, "a dropped events");
out:
	rd_disconnect(a);
	rd_disconnect(b);
	rd_disconnect(none);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
}

static void brightness_without_backlight_is_refused(void)
{
	struct daemon d;
	struct rd_conn *c;
	struct rd_power pw;
	struct rd_error e;
	uint32_t req;

	if (start(&d, false, NULL) < 0) {
		CHECK(0, "daemon_start");
		return;
	}
	c = open_conn(&d);
	if (c) {
		CHECK(rd_subscribe(c, RD_EVENT_POWER) == 0, "subscribe");
		CHECK(rd_set_brightness(c, 50) == 0, "brightness");
		req = rd_last_request(c);
		CHECK(rd_sync(c, &e) == -EBADFD && e.request == req && e.code == RD_REFUSED_STATE &&
			      strstr(e.message, "backlight"),
		      "refusal: request %u (of %u), code %u, '%s'", e.request, req, e.code,
		      e.message);
		CHECK(next_power(c, &pw, 200) == 0, "a refused brightness sent an event");
		/* the mem backend blanks with no backlight at all */
		CHECK(rd_blank(c, true) == 0 && rd_sync(c, NULL) == 0 && daemon_blanked(&d) == 1,
		      "blank without a backlight: header %ld", daemon_blanked(&d));
		CHECK(next_power(c, &pw, HARNESS_TIMEOUT_MS) == 1 &&
			      power_is(&pw, true, RD_BRIGHTNESS_NONE, RD_POWER_REQUEST),
		      "event {%d, %d, %d}", pw.blanked, pw.brightness, pw.reason);
		CHECK(rd_blank(c, false) == 0 && rd_sync(c, NULL) == 0 && daemon_blanked(&d) == 0,
		      "unblank");
	}
	rd_disconnect(c);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
}

/* The idle timeout blanks (reason idle); a frame wakes the display (reason wake). */
static void idle_blank_and_wake_reasons(void)
{
	struct daemon d;
	struct rd_conn *c, *watcher;
	struct rd_power pw;
	int64_t t0, frame;

	if (start(&d, true, "2") < 0) {
		CHECK(0, "daemon_start");
		return;
	}
	c = open_conn(&d);
	watcher = open_conn(&d);
	if (c && watcher) {
		CHECK(rd_subscribe(watcher, RD_EVENT_POWER) == 0 && rd_sync(watcher, NULL) == 0,
		      "subscribe");
		t0 = now_ms();
		CHECK(next_power(watcher, &pw, HARNESS_TIMEOUT_MS) == 1 && pw.blanked &&
			      pw.reason == RD_POWER_IDLE && daemon_blanked(&d) == 1,
		      "idle: {%d, %d, %d}, header %ld", pw.blanked, pw.brightness, pw.reason,
		      daemon_blanked(&d));
		printf("# idle blank after %lld ms (timeout 2 s)\n", (long long)(now_ms() - t0));
		rd_clear(c, 0xff00ff00);
		frame = rd_present(c);
		CHECK(frame > 0 && rd_wait_presented(c, (uint32_t)frame, HARNESS_TIMEOUT_MS) == 0,
		      "present");
		CHECK(next_power(watcher, &pw, HARNESS_TIMEOUT_MS) == 1 && !pw.blanked &&
			      pw.reason == RD_POWER_WAKE && daemon_blanked(&d) == 0,
		      "wake: {%d, %d, %d}, header %ld", pw.blanked, pw.brightness, pw.reason,
		      daemon_blanked(&d));
	}
	rd_disconnect(c);
	rd_disconnect(watcher);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
}

/* A running rasterctl: its standard output and error. */
struct ctl {
	pid_t pid;
	int out, err;
};

/* Start rasterctl with args (NULL-terminated) on d's socket, stdin from text (or none). */
static bool ctl_start(struct ctl *r, const struct daemon *d, const char *const *args,
		      const char *text)
{
	const char *argv[16] = {"rasterctl"};
	int out[2], err[2], in[2];

	for (int i = 0; args[i] && i < 14; i++)
		argv[i + 1] = args[i];
	if (pipe(out) || pipe(err) || pipe(in))
		return false;
	if (text && write(in[1], text, strlen(text)) != (ssize_t)strlen(text))
		return false;
	close(in[1]);
	r->pid = fork();
	if (r->pid == 0) {
		dup2(in[0], 0);
		dup2(out[1], 1);
		dup2(err[1], 2);
		close(out[0]);
		close(err[0]);
		setenv("RASTERD_SOCKET", d->socket, 1);
		execv(RASTERCTL_BIN, (char *const *)argv);
		_exit(127);
	}
	close(in[0]);
	close(out[1]);
	close(err[1]);
	r->out = out[0];
	r->err = err[0];
	return r->pid > 0;
}

/* Read what is left of fd into buf (NUL-terminated). */
static void read_rest(int fd, char *buf, size_t cap)
{
	size_t len = 0;
	ssize_t n;

	while (len + 1 < cap && (n = read(fd, buf + len, cap - 1 - len)) > 0)
		len += (size_t)n;
	buf[len] = '\0';
}

/* Wait for it: the exit status (-1 if killed), its stderr in err. */
static int ctl_finish(struct ctl *r, char *err, size_t cap)
{
	int status = -1;

	read_rest(r->err, err, cap);
	close(r->out);
	close(r->err);
	waitpid(r->pid, &status, 0);
	return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static int ctl_run(const struct daemon *d, const char *const *args, const char *text, char *err,
		   size_t cap)
{
	struct ctl r;

	if (!ctl_start(&r, d, args, text))
		return -1;
	return ctl_finish(&r, err, cap);
}

/* One line of fd (without its newline) within timeout_ms: whether a whole one came. */
static bool read_line(int fd, char *buf, size_t cap, int timeout_ms)
{
	struct pollfd p = {.fd = fd, .events = POLLIN};
	int64_t end = now_ms() + timeout_ms;
	size_t len = 0;

	while (len + 1 < cap && now_ms() < end) {
		if (poll(&p, 1, (int)(end - now_ms())) <= 0)
			continue;
		if (read(fd, buf + len, 1) != 1)
			break;
		if (buf[len] == '\n') {
			buf[len] = '\0';
			return true;
		}
		len++;
	}
	buf[len] = '\0';
	return false;
}

/*
 * Whether rasterctl's events loop runs: it makes its signalfd once the
 * daemon has taken its subscription (watch.h).
 */
static bool listening(pid_t pid, int timeout_ms)
{
	char dir[64], link[64 + 256 + 2], target[64];
	int64_t end = now_ms() + timeout_ms;

	snprintf(dir, sizeof(dir), "/proc/%d/fd", (int)pid);
	while (now_ms() < end) {
		DIR *dp = opendir(dir);
		struct dirent *e;
		bool found = false;

		while (dp && (e = readdir(dp))) {
			ssize_t n;

			snprintf(link, sizeof(link), "%s/%s", dir, e->d_name);
			n = readlink(link, target, sizeof(target) - 1);
			target[n > 0 ? n : 0] = '\0';
			found |= !strcmp(target, "anon_inode:[signalfd]");
		}
		if (dp)
			closedir(dp);
		if (found)
			return true;
		usleep(5000);
	}
	return false;
}

static void rasterctl_events_through_a_pipe(void)
{
	struct daemon d;
	struct rd_conn *c = NULL;
	struct ctl r;
	char line[128], err[512], rest[256];

	if (start(&d, true, NULL) < 0) {
		CHECK(0, "daemon_start");
		return;
	}
	if (!ctl_start(&r, &d, (const char *[]){"events", "2", NULL}, NULL)) {
		CHECK(0, "rasterctl did not start");
		daemon_stop(&d);
		return;
	}
	c = open_conn(&d);
	CHECK(listening(r.pid, HARNESS_TIMEOUT_MS), "rasterctl never listened");
	CHECK(c && rd_set_brightness(c, 40) == 0 && rd_sync(c, NULL) == 0, "brightness 40");
	/* read before the next change: the line was flushed on its own */
	CHECK(read_line(r.out, line, sizeof(line), HARNESS_TIMEOUT_MS) &&
		      !strcmp(line, "power blanked=0 brightness=40 reason=request"),
	      "first line '%s'", line);
	CHECK(c && rd_blank(c, true) == 0 && rd_sync(c, NULL) == 0, "blank");
	CHECK(read_line(r.out, line, sizeof(line), HARNESS_TIMEOUT_MS) &&
		      !strcmp(line, "power blanked=1 brightness=40 reason=request"),
	      "second line '%s'", line);
	/* a third change finds rasterctl gone, or prints nothing more */
	rd_blank(c, false);
	rd_sync(c, NULL);
	read_rest(r.out, rest, sizeof(rest));
	CHECK(!rest[0], "printed past its count: '%s'", rest);
	CHECK(ctl_finish(&r, err, sizeof(err)) == 0, "exit status, stderr '%s'", err);
	rd_disconnect(c);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
}

static void rasterctl_events_ends_on_signals(void)
{
	static const int sigs[] = {SIGINT, SIGTERM};
	struct daemon d;
	struct ctl r;
	char err[512];

	if (start(&d, false, NULL) < 0) {
		CHECK(0, "daemon_start");
		return;
	}
	for (int i = 0; i < 2; i++) {
		if (!ctl_start(&r, &d, (const char *[]){"events", NULL}, NULL))
			continue;
		CHECK(listening(r.pid, HARNESS_TIMEOUT_MS), "rasterctl never listened");
		kill(r.pid, sigs[i]);
		CHECK(ctl_finish(&r, err, sizeof(err)) == 0, "%s: exit status, stderr '%s'",
		      strsignal(sigs[i]), err);
	}
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
}

static void rasterctl_blank_unblank_brightness(void)
{
	struct daemon d;
	char err[512];

	if (start(&d, true, NULL) < 0) {
		CHECK(0, "daemon_start");
		return;
	}
	CHECK(ctl_run(&d, (const char *[]){"brightness", "30", NULL}, NULL, err, sizeof(err)) ==
			      0 &&
		      get("brightness") == value_of(30),
	      "brightness 30: file %ld, stderr '%s'", get("brightness"), err);
	CHECK(ctl_run(&d, (const char *[]){"blank", NULL}, NULL, err, sizeof(err)) == 0 &&
		      daemon_blanked(&d) == 1,
	      "blank: header %ld, stderr '%s'", daemon_blanked(&d), err);
	CHECK(ctl_run(&d, (const char *[]){"unblank", NULL}, NULL, err, sizeof(err)) == 0 &&
		      daemon_blanked(&d) == 0,
	      "unblank: header %ld, stderr '%s'", daemon_blanked(&d), err);
	CHECK(ctl_run(&d, (const char *[]){"brightness", "101", NULL}, NULL, err, sizeof(err)) ==
			      1 &&
		      strstr(err, "0 .. 100") && get("brightness") == value_of(30),
	      "brightness 101: file %ld, stderr '%s'", get("brightness"), err);
	CHECK(ctl_run(&d, (const char *[]){"run", "-", NULL}, "brightness 60\nblank\n", err,
		      sizeof(err)) == 0 &&
		      get("brightness") == 0 && daemon_blanked(&d) == 1,
	      "scene: file %ld (blanked, no bl_power: 0), header %ld, stderr '%s'",
	      get("brightness"), daemon_blanked(&d), err);
	CHECK(ctl_run(&d, (const char *[]){"run", "-", NULL}, "unblank\nclear 0xff0000\n", err,
		      sizeof(err)) == 0 &&
		      daemon_blanked(&d) == 0,
	      "scene unblank: header %ld, stderr '%s'", daemon_blanked(&d), err);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	if (start(&d, false, NULL) < 0) {
		CHECK(0, "daemon_start");
		return;
	}
	CHECK(ctl_run(&d, (const char *[]){"brightness", "30", NULL}, NULL, err, sizeof(err)) ==
			      1 &&
		      strstr(err, "refused") && strstr(err, "backlight"),
	      "brightness without a backlight: stderr '%s'", err);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
}

int main(void)
{
	signal(SIGPIPE, SIG_IGN);
	snprintf(backlight, sizeof(backlight), "/tmp/rasterd-bl-XXXXXX");
	if (!mkdtemp(backlight)) {
		printf("not ok - mkdtemp\n");
		return 1;
	}
	RUN(power_events_follow_blank_and_brightness);
	RUN(brightness_without_backlight_is_refused);
	RUN(idle_blank_and_wake_reasons);
	RUN(rasterctl_events_through_a_pipe);
	RUN(rasterctl_events_ends_on_signals);
	RUN(rasterctl_blank_unblank_brightness);
	remove_backlight();
	return check_done();
}
