// SPDX-License-Identifier: MIT
/*
 * The VM bench's client, run in the guest against rasterd on a real
 * driver: frames presented back to back, each waited for, with the whole
 * layer damaged ("full") or a rectangle of 1% of the display ("damage").
 * Prints one line: mode, frames, presents per second, mean and maximum
 * PRESENT to PRESENTED latency, and the time of a memcpy of one XRGB8888
 * frame in the same guest for scale.
 * usage: vmbench full|damage FRAMES
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rasterd.h"

static uint64_t now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* Best of 20 copies of a width x height XRGB8888 frame. */
static uint64_t memcpy_ns(uint32_t width, uint32_t height)
{
	size_t size = (size_t)width * height * 4;
	char *a = malloc(size), *b = malloc(size);
	uint64_t best = UINT64_MAX;

	if (!a || !b) {
		free(a);
		free(b);
		return 0;
	}
	memset(a, 1, size);
	memset(b, 2, size);
	for (int i = 0; i < 20; i++) {
		uint64_t t0 = now_ns();

		memcpy(b, a, size);
		uint64_t t = now_ns() - t0;

		best = t < best ? t : best;
		a[i] = b[size - 1 - (size_t)i];
	}
	free(a);
	free(b);
	return best;
}

/* One frame: damage, present, wait; its latency in ns, or a negative errno. */
static int64_t frame(struct rd_conn *c, const struct rd_info *info, bool full, unsigned i)
{
	uint32_t argb = i % 2 ? 0xff2060a0 : 0xffa06020;
	uint64_t t0 = now_ns();
	int ret;

	if (full) {
		ret = rd_clear(c, argb);
	} else {
		rd_set_color(c, argb);
		ret = rd_rect(c, 0, 0, info->width / 10.0f, info->height / 10.0f);
	}
	int64_t n = ret < 0 ? ret : rd_present(c);

	if (n < 0)
		return n;
	ret = rd_wait_presented(c, (uint32_t)n, 5000);
	return ret < 0 ? ret : (int64_t)(now_ns() - t0);
}

int main(int argc, char **argv)
{
	struct rd_conn *c;
	unsigned frames = argc > 2 ? (unsigned)atoi(argv[2]) : 0;
	bool full = argc > 1 && strcmp(argv[1], "full") == 0;
	int ret;

	if (argc != 3 || (!full && strcmp(argv[1], "damage")) || frames < 1) {
		fprintf(stderr, "usage: vmbench full|damage FRAMES\n");
		return 2;
	}
	ret = rd_connect(NULL, &c);
	if (ret < 0) {
		fprintf(stderr, "vmbench: connect: %s\n", strerror(-ret));
		return 1;
	}
	const struct rd_info *info = rd_info(c);
	uint64_t sum = 0, max = 0, t0 = now_ns();

	for (unsigned i = 0; i < frames; i++) {
		int64_t t = frame(c, info, full, i);

		if (t < 0) {
			fprintf(stderr, "vmbench: frame %u: %s\n", i, strerror((int)-t));
			return 1;
		}
		sum += (uint64_t)t;
		max = (uint64_t)t > max ? (uint64_t)t : max;
	}
	double secs = (double)(now_ns() - t0) / 1e9;

	printf("%s frames %u presents_per_s %.1f latency_mean_ms %.3f latency_max_ms %.3f "
	       "memcpy_frame_ms %.3f\n",
	       argv[1], frames, frames / secs, sum / 1e6 / frames, max / 1e6,
	       memcpy_ns(info->width, info->height) / 1e6);
	rd_disconnect(c);
	return 0;
}
