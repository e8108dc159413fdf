/* SPDX-License-Identifier: MIT */
/*
 * The daemon driven through librasterd, as applications use it: the info
 * from the handshake, a frame presented and waited for, a refusal matched to
 * the library's request number, and a snapshot equal to the front page.
 */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "harness.h"
#include "rasterd.h"

static struct daemon d;

static void draw_present_and_snapshot(void)
{
	struct rd_conn *c = NULL;
	uint32_t *px = calloc(100 * 80, 4);
	struct front f = {0};
	int64_t frame;

	CHECK(rd_connect(d.socket, &c) == 0 && px, "connect");
	if (!c || !px)
		goto out;
	CHECK(rd_info(c)->width == 100 && rd_info(c)->height == 80, "info %ux%u", rd_info(c)->width,
	      rd_info(c)->height);
	rd_clear(c, 0xff303030);
	rd_set_color(c, 0xffff8000);
	rd_rect(c, 10, 10, 30, 20);
	frame = rd_present(c);
	CHECK(frame == 1, "frame %lld", (long long)frame);
	CHECK(rd_wait_presented(c, 1, HARNESS_TIMEOUT_MS) == 0, "frame 1 never presented");
	CHECK(front_read(&d, &f) == 0, "front page");
	CHECK(f.xrgb && f.xrgb[15 * 100 + 15] == 0xff8000 && f.xrgb[0] == 0x303030,
	      "front page %#x %#x", f.xrgb ? f.xrgb[15 * 100 + 15] : 0, f.xrgb ? f.xrgb[0] : 0);
	CHECK(rd_snapshot(c, 0, 0, 0, 0, px) == 0, "snapshot");
	for (int i = 0; f.xrgb && i < 100 * 80; i++) {
		if ((px[i] & 0xffffff) != f.xrgb[i]) {
			CHECK(0, "pixel %d: snapshot %#x, front %#x", i, px[i], f.xrgb[i]);
			break;
		}
	}
out:
	front_free(&f);
	free(px);
	rd_disconnect(c);
}

static void refusal_names_the_request(void)
{
	struct rd_conn *c = NULL;
	struct rd_error err;
	uint32_t bad;

	CHECK(rd_connect(d.socket, &c) == 0, "connect");
	if (!c)
		return;
	rd_set_color(c, 0xffffffff);
	rd_layer(c, 0, 0, 20000, 20000, 0, true);
	bad = rd_last_request(c);
	rd_rect(c, 1, 1, 5, 5);
	CHECK(rd_sync(c, &err) < 0, "oversized layer not refused");
	CHECK(err.request == bad && err.code == RD_REFUSED_LIMIT,
	      "refusal of request %u code %u, "
	      "expected %u code %u",
	      err.request, err.code, bad, RD_REFUSED_LIMIT);
	CHECK(rd_sync(c, NULL) == 0, "connection unusable after the refusal");
	rd_disconnect(c);
}

int main(void)
{
	if (daemon_start(&d, "100x80", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(draw_present_and_snapshot);
	RUN(refusal_names_the_request);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
