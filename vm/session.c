// SPDX-License-Identifier: MIT
/*
 * The VM suite's client session over librasterd. At each checkpoint it
 * asks whoever holds fd 3 for a picture of the display ("dump NAME", one
 * answer line): in the guest that is the host taking a QEMU screendump, on
 * the host it is vm/check.py reading the mem backend's front page. Both
 * run this same session, so the pictures must agree.
 *
 * The session: a scene, drawing left unpresented, small damage presented
 * frame after frame (both scanout buffers take turns), and a second client
 * killed in the middle of its frame.
 * usage: session      (the daemon's socket from $RASTERD_SOCKET)
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "rasterd.h"

#define LINK_FD 3
#define WAIT_MS 5000

/* $DUMP_PREFIX names the backend in the guest's dumps. */
static int checkpoint(const char *name)
{
	const char *prefix = getenv("DUMP_PREFIX");
	char c = 0;

	dprintf(LINK_FD, "dump %s%s\n", prefix ? prefix : "", name);
	while (read(LINK_FD, &c, 1) == 1 && c != '\n')
		;
	return c == '\n' ? 0 : -EIO;
}

/* Present and wait until the frame is on screen. */
static int show(struct rd_conn *c)
{
	int64_t frame = rd_present(c);

	return frame < 0 ? (int)frame : rd_wait_presented(c, (uint32_t)frame, WAIT_MS);
}

static void draw_scene(struct rd_conn *c)
{
	static const struct rd_point tri[] = {{40, 40}, {600, 80}, {320, 440}};
	static const struct rd_point zigzag[] = {
		{20, 460},
		{200, 300},
		{400, 420},
		{620, 240},
	};
	static const struct rd_point frame[] = {
		{400, 200}, {620, 200}, {620, 460}, {400, 460},
		{450, 250}, {570, 250}, {570, 410}, {450, 410},
	};
	static const uint32_t frame_counts[] = {4, 4};
	static const uint32_t one[] = {3};

	rd_clear(c, 0xff102030);
	rd_set_aa(c, RD_AA_EXACT, 0);
	rd_set_color(c, 0xffe0c040);
	rd_polygon(c, tri, one, 1);
	rd_set_color(c, 0xc040a0ff);
	rd_set_stroke(c, 6, RD_CAP_ROUND, RD_JOIN_ROUND, 4);
	rd_polyline(c, zigzag, 4, false);
	rd_set_fill_rule(c, RD_FILL_EVEN_ODD);
	rd_set_color(c, 0x80ff8000);
	rd_polygon(c, frame, frame_counts, 2);
	rd_set_aa(c, RD_AA_NONE, 0);
	rd_set_stroke(c, 1, RD_CAP_BUTT, RD_JOIN_MITER, 4);
	rd_set_color(c, 0xff00ff00);
	rd_line(c, 0, 0, 639, 479);
}

/* Three small presents: each buffer gets what it missed. */
static int small_damage(struct rd_conn *c)
{
	static const struct rd_point tip[] = {{50.5f, 10}, {58, 10}, {54, 18.5f}};
	static const uint32_t one[] = {3};
	int ret;

	rd_set_color(c, 0xffffffff);
	rd_rect(c, 10, 10, 8, 8);
	ret = show(c);
	if (ret == 0 && (ret = checkpoint("small1")) == 0) {
		rd_rect(c, 30, 10, 8, 8);
		ret = show(c);
	}
	if (ret == 0 && (ret = checkpoint("small2")) == 0) {
		rd_set_color(c, 0xff0000ff);
		rd_set_aa(c, RD_AA_EXACT, 0);
		rd_polygon(c, tip, one, 1);
		ret = show(c);
	}
	return ret ? ret : checkpoint("small3");
}

/* A second client draws over everything, then dies before presenting. */
static int killed_client(void)
{
	static const struct rd_point half[] = {{0, 0}, {640, 0}, {320, 480}};
	static const uint32_t one[] = {3};
	int ready[2], status;
	char c;

	if (pipe(ready) < 0)
		return -errno;
	pid_t pid = fork();

	if (pid == 0) {
		struct rd_conn *b;

		if (rd_connect(NULL, &b) == 0) {
			rd_clear(b, 0xffff00ff);
			rd_polygon(b, half, one, 1);
			rd_sync(b, NULL);
		}
		if (write(ready[1], "r", 1) == 1)
			pause();
		_exit(1);
	}
	close(ready[1]);
	bool drew = pid > 0 && read(ready[0], &c, 1) == 1;

	close(ready[0]);
	if (pid > 0) {
		kill(pid, SIGKILL);
		waitpid(pid, &status, 0);
	}
	return drew ? checkpoint("after-kill") : -ECHILD;
}

static int session(struct rd_conn *c)
{
	int ret;

	draw_scene(c);
	ret = show(c);
	if (ret == 0 && (ret = checkpoint("scene")) == 0) {
		rd_set_color(c, 0xffff0000);
		rd_rect(c, 100, 100, 300, 200);
		ret = rd_sync(c, NULL);
	}
	if (ret == 0 && (ret = checkpoint("unpresented")) == 0)
		ret = show(c);
	if (ret == 0 && (ret = checkpoint("presented")) == 0)
		ret = small_damage(c);
	return ret ? ret : killed_client();
}

int main(void)
{
	struct rd_conn *c;
	int ret = checkpoint("start");

	if (ret == 0)
		ret = rd_connect(NULL, &c);
	if (ret == 0) {
		ret = session(c);
		rd_disconnect(c);
	}
	if (ret)
		fprintf(stderr, "session: %s\n", strerror(-ret));
	return ret ? 1 : 0;
}
