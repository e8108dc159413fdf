// SPDX-License-Identifier: MIT
/* The well-behaved probe client and the daemon's resources from /proc. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "probe.h"

/* The daemon is built like this test: with ASan in check-sanitize. */
#if defined(__SANITIZE_ADDRESS__)
#define PROBE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PROBE_ASAN 1
#endif
#endif
#ifndef PROBE_ASAN
#define PROBE_ASAN 0
#endif

#define PROBE_BOUND_MS 250.0
#define PROBE_ASAN_BOUND_MS 1000.0
#define PROBE_WRAPPED_BOUND_MS 5000.0

double probe_bound_ms(void)
{
	const char *w = getenv("RASTERD_WRAPPER");

	if (w && *w)
		return PROBE_WRAPPED_BOUND_MS;
	return PROBE_ASAN ? PROBE_ASAN_BOUND_MS : PROBE_BOUND_MS;
}

int probe_open(struct probe *p, const struct daemon *d)
{
	memset(p, 0, sizeof(*p));
	p->d = d;
	p->c = client_open(d);
	if (!p->c)
		return -1;
	client_layer(p->c, 0, 0, 0, 0, 1 << 30, true);
	return client_sync(p->c);
}

void probe_close(struct probe *p)
{
	client_close(p->c);
	p->c = NULL;
}

static double now_ms(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* A colour of its own per frame, opaque, never black. */
static uint32_t frame_color(uint32_t n)
{
	return 0xff000000u | ((n * 2654435761u) & 0xffffff) | 0x010101u;
}

static int front_shows(const struct daemon *d, uint32_t xrgb)
{
	struct front f;
	int ret = front_read(d, &f);

	if (ret == 0 && (f.xrgb[0] != xrgb || f.xrgb[f.width * f.height - 1] != xrgb)) {
		printf("#   front page shows %06x, the probe drew %06x\n", f.xrgb[0], xrgb);
		ret = -1;
	}
	front_free(&f);
	return ret;
}

int probe_frame(struct probe *p)
{
	return probe_frame_within(p, 0);
}

int probe_frame_within(struct probe *p, double extra_ms)
{
	uint32_t argb = frame_color(++p->frames);
	double t0, ms;
	int ret;

	if (!p->c)
		return -1;
	client_clear(p->c, argb);
	t0 = now_ms();
	if (client_present_wait(p->c) == 0) {
		printf("#   probe frame %u: no PRESENTED\n", p->frames);
		return -1;
	}
	ms = now_ms() - t0;
	if (ms > p->max_ms)
		p->max_ms = ms;
	ret = front_shows(p->d, argb & 0xffffff);
	if (ret == 0 && ms > probe_bound_ms() + extra_ms) {
		printf("#   probe frame %u took %.1f ms (bound %.0f ms)\n", p->frames, ms,
		       probe_bound_ms() + extra_ms);
		ret = PROBE_LATE;
	}
	return ret;
}

long proc_rss_kb(pid_t pid)
{
	char path[64], line[256];
	long kb = -1;
	FILE *f;

	snprintf(path, sizeof(path), "/proc/%d/status", (int)pid);
	f = fopen(path, "r");
	while (f && fgets(line, sizeof(line), f)) {
		if (sscanf(line, "VmRSS: %ld kB", &kb) == 1)
			break;
	}
	if (f)
		fclose(f);
	return kb;
}

bool proc_rss_exact(void)
{
	const char *w = getenv("RASTERD_WRAPPER");

	return !PROBE_ASAN && !(w && *w);
}

int proc_fd_count(pid_t pid)
{
	char path[64];
	struct dirent *e;
	DIR *dir;
	int n = 0;

	snprintf(path, sizeof(path), "/proc/%d/fd", (int)pid);
	dir = opendir(path);
	if (!dir)
		return -1;
	while ((e = readdir(dir)))
		n += e->d_name[0] != '.';
	closedir(dir);
	return n;
}
