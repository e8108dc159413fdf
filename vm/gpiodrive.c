/* SPDX-License-Identifier: MIT */
/*
 * Drives a gpio-sim input: each STEP "up" or "down" writes pull-up or
 * pull-down to the line's sim_gpioN/pull file, and each number waits that
 * many milliseconds after the start of the write before it. Prints
 * "T0 T1 up|down" per write: CLOCK_MONOTONIC ns just before and after it,
 * so a test can tell when each edge was driven.
 * usage: gpiodrive PULLFILE STEP...
 */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static int64_t ns_of(const struct timespec *ts)
{
	return (int64_t)ts->tv_sec * 1000000000 + ts->tv_nsec;
}

static void add_ms(struct timespec *ts, long ms)
{
	int64_t t = ns_of(ts) + (int64_t)ms * 1000000;

	ts->tv_sec = (time_t)(t / 1000000000);
	ts->tv_nsec = (long)(t % 1000000000);
}

static int drive(int fd, const char *step)
{
	const char *value = strcmp(step, "up") == 0 ? "pull-up" : "pull-down";
	struct timespec t0, t1;
	ssize_t n;

	clock_gettime(CLOCK_MONOTONIC, &t0);
	n = pwrite(fd, value, strlen(value), 0);
	clock_gettime(CLOCK_MONOTONIC, &t1);
	if (n != (ssize_t)strlen(value)) {
		fprintf(stderr, "gpiodrive: writing %s: %s\n", value, strerror(errno));
		return -1;
	}
	printf("%" PRId64 " %" PRId64 " %s\n", ns_of(&t0), ns_of(&t1), step);
	return 0;
}

int main(int argc, char **argv)
{
	struct timespec start;
	int fd;

	if (argc < 3) {
		fprintf(stderr, "usage: gpiodrive PULLFILE STEP...\n");
		return 2;
	}
	fd = open(argv[1], O_WRONLY);
	if (fd < 0) {
		fprintf(stderr, "gpiodrive: %s: %s\n", argv[1], strerror(errno));
		return 1;
	}
	clock_gettime(CLOCK_MONOTONIC, &start);
	for (int i = 2; i < argc; i++) {
		char *end;
		long ms = strtol(argv[i], &end, 10);

		if (*end == '\0' && end != argv[i] && ms >= 0) {
			add_ms(&start, ms);
			clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &start, NULL);
		} else if (strcmp(argv[i], "up") == 0 || strcmp(argv[i], "down") == 0) {
			clock_gettime(CLOCK_MONOTONIC, &start);
			if (drive(fd, argv[i]) < 0)
				return 1;
		} else {
			fprintf(stderr, "gpiodrive: bad step '%s'\n", argv[i]);
			return 2;
		}
	}
	close(fd);
	return 0;
}
