/* SPDX-License-Identifier: MIT */
/*
 * The real daemon on --backend gud, its display the fake of fake_gud.h (the
 * daemon, a child process, reaches it through umockdev's preload library
 * and the testbed this process serves): a scene drawn through the protocol
 * must show on the fake exactly as on a second daemon's mem backend given
 * the same requests, after a whole and a partial frame, and again after the
 * display vanished in the middle of a flush and came back.
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../check.h"
#include "fake_gud.h"
#include "harness.h"

#define W 160
#define H 120

/* rasterd on the gud backend, on a socket in a directory of its own. */
static int start_gud(struct daemon *d)
{
	snprintf(d->dir, sizeof(d->dir), "/tmp/rasterd-gud-XXXXXX");
	if (!mkdtemp(d->dir))
		return -1;
	snprintf(d->socket, sizeof(d->socket), "%s/sock", d->dir);
	snprintf(d->mem, sizeof(d->mem), "%s/unused", d->dir);
	d->pid = fork();
	if (d->pid < 0)
		return -1;
	if (d->pid == 0) {
		execl(RASTERD_BIN, RASTERD_BIN, "--backend", "gud:,format=xrgb8888", "--socket",
		      d->socket, "--log-level",
		      getenv("TEST_DAEMON_LOG") ? getenv("TEST_DAEMON_LOG") : "error",
		      (char *)NULL);
		_exit(127);
	}
	for (int i = 0; i < 2000; i++) {
		struct client *c = client_connect(d);

		if (c) {
			client_close(c);
			return 0;
		}
		if (waitpid(d->pid, NULL, WNOHANG) == d->pid)
			return -1;
		usleep(10000);
	}
	return -1;
}

/* The same requests to both daemons; true when both frames were presented. */
static bool draw(struct client *const c[2], int step)
{
	bool ok = true;

	for (int i = 0; i < 2; i++) {
		if (step == 0)
			client_clear(c[i], 0xff203040u);
		client_color(c[i], 0xffe08020u + (uint32_t)step * 0x1030);
		client_rect(c[i], 10.5f + 30 * step, 12.25f, 47.5f, 31.0f);
		client_color(c[i], 0x8040f0c0u);
		client_rect(c[i], 100, 50 + 10 * step, 40, 40);
		uint32_t frame = client_present_wait(c[i]);

		CHECK(frame != 0, "%s daemon: no PRESENTED for frame %d", i ? "mem" : "gud", step);
		ok = ok && frame != 0;
	}
	return ok;
}

/* Pixels of the fake's XRGB8888 framebuffer that differ from the mem daemon's front page. */
static long differences(struct fake_gud *f, const struct daemon *mem)
{
	struct front front;
	size_t size;
	uint8_t *fb = fake_gud_framebuffer(f, &size);
	long bad = 0;

	if (front_read(mem, &front) < 0 || size != (size_t)W * H * 4 || front.width != W) {
		free(fb);
		return -1;
	}
	for (size_t i = 0; i < (size_t)W * H; i++) {
		uint32_t p = (uint32_t)fb[4 * i] | (uint32_t)fb[4 * i + 1] << 8 |
			     (uint32_t)fb[4 * i + 2] << 16;

		bad += p != front.xrgb[i];
	}
	front_free(&front);
	free(fb);
	return bad;
}

static void the_daemon_draws_on_the_usb_display_as_on_memory(void)
{
	struct fake_gud_model m = {
		.vid = GUD_VID_LINUX_GADGET,
		.pid = GUD_PID_LINUX_GADGET,
		.formats = {GUD_FORMAT_XRGB8888, GUD_FORMAT_RGB565},
		.nformats = 2,
		.modes = {{.clock = 1000,
			   .hdisplay = W,
			   .vdisplay = H,
			   .flags = GUD_MODE_FLAG_PREFERRED}},
		.nmodes = 1,
		.compression = GUD_COMPRESSION_LZ4,
		.max_buffer_size = 20000,
		.flags = GUD_DISPLAY_FLAG_STATUS_ON_SET,
	};
	UMockdevTestbed *tb = umockdev_testbed_new();
	struct fake_gud *f = fake_gud_new(tb, &m, 2);
	struct daemon gud = {0}, mem = {0};
	struct client *c[2] = {NULL, NULL};
	struct fake_gud_stats st;

	CHECK(f && start_gud(&gud) == 0, "the gud daemon started");
	CHECK(daemon_start(&mem, "160x120:xrgb8888", NULL) == 0, "the mem daemon started");
	c[0] = client_open(&gud);
	c[1] = client_open(&mem);
	CHECK(c[0] && c[1] && c[0]->welcome.width == W && c[0]->welcome.height == H,
	      "both welcome, %ux%u", c[0] ? c[0]->welcome.width : 0,
	      c[0] ? c[0]->welcome.height : 0);
	if (!c[0] || !c[1])
		goto out;
	CHECK(draw(c, 0), "first frame");
	CHECK(differences(f, &mem) == 0, "first frame: %ld pixels differ", differences(f, &mem));
	CHECK(draw(c, 1), "second frame");
	CHECK(differences(f, &mem) == 0, "partial frame: %ld pixels differ", differences(f, &mem));
	fake_gud_stats(f, &st);
	CHECK(st.lz4_bands > 0 && st.status_requests > 0, "%u LZ4 bands, %u GET_STATUS",
	      st.lz4_bands, st.status_requests);

	/* Gone during a flush: frames go on; back, it shows the latest. */
	fake_gud_arm(f, FAKE_VANISH_BULK, 1);
	CHECK(draw(c, 2), "frame during the unplug");
	fake_gud_unplug(f);
	CHECK(draw(c, 3), "frame while unplugged");
	fake_gud_replug(f, 3);
	long bad = -1;

	for (int i = 0; i < 100 && bad != 0; i++) {
		usleep(50000);
		bad = differences(f, &mem);
	}
	CHECK(bad == 0, "after replug: %ld pixels differ", bad);
out:
	client_close(c[0]);
	client_close(c[1]);
	CHECK(daemon_stop(&gud) == 0, "the gud daemon exits cleanly");
	CHECK(daemon_stop(&mem) == 0, "the mem daemon exits cleanly");
	fake_gud_free(f);
	g_object_unref(tb);
}

int main(void)
{
	signal(SIGPIPE, SIG_IGN);
	RUN(the_daemon_draws_on_the_usb_display_as_on_memory);
	return check_done();
}
