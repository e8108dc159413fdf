/* SPDX-License-Identifier: MIT */
/*
 * libgpiod from the guest, to prove the gpio-sim harness without rasterd
 * and to hold a line against it. CHIP is what gpiod_chip_open_lookup()
 * takes (name, path, label, number), LINE a number or a line name.
 *
 *	gpioprobe info CHIP            "label L lines N", then "OFFSET NAME CONSUMER"
 *	                               per line ("-" for none)
 *	gpioprobe out CHIP LINE V...   requests the line as an output at the first
 *	                               value, sets each next one 20 ms later; prints
 *	                               "T0 T1 V" (CLOCK_MONOTONIC ns around each)
 *	gpioprobe edges CHIP LINE N    waits for N edges (5 s each at most); prints
 *	                               "ready", then "T rising|falling" per edge with
 *	                               the kernel's timestamp
 *	gpioprobe hold CHIP LINE       holds the line as an output (consumer
 *	                               "gpioprobe") until its standard input ends;
 *	                               prints "held" once it has it
 */
#include <errno.h>
#include <gpiod.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define CONSUMER "gpioprobe"

static int64_t now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static struct gpiod_line *find_line(struct gpiod_chip *chip, const char *spec)
{
	char *end;
	unsigned long n = strtoul(spec, &end, 10);

	if (*end == '\0' && end != spec)
		return gpiod_chip_get_line(chip, (unsigned int)n);
	return gpiod_chip_find_line(chip, spec);
}

static int info(struct gpiod_chip *chip)
{
	unsigned int n = gpiod_chip_num_lines(chip);

	printf("label %s lines %u\n", gpiod_chip_label(chip), n);
	for (unsigned int i = 0; i < n; i++) {
		struct gpiod_line *line = gpiod_chip_get_line(chip, i);
		const char *name = line ? gpiod_line_name(line) : NULL;
		const char *consumer = line ? gpiod_line_consumer(line) : NULL;

		printf("%u %s %s\n", i, name ? name : "-", consumer ? consumer : "-");
	}
	return 0;
}

static int out(struct gpiod_line *line, int argc, char **argv)
{
	int64_t t0 = now_ns();

	if (gpiod_line_request_output(line, CONSUMER, atoi(argv[0])) < 0)
		return -errno;
	printf("%" PRId64 " %" PRId64 " %d\n", t0, now_ns(), atoi(argv[0]));
	for (int i = 1; i < argc; i++) {
		usleep(20000);
		t0 = now_ns();
		if (gpiod_line_set_value(line, atoi(argv[i])) < 0)
			return -errno;
		printf("%" PRId64 " %" PRId64 " %d\n", t0, now_ns(), atoi(argv[i]));
	}
	return 0;
}

static int edges(struct gpiod_line *line, int count)
{
	const struct timespec timeout = {.tv_sec = 5};
	struct gpiod_line_event ev;

	if (gpiod_line_request_both_edges_events(line, CONSUMER) < 0)
		return -errno;
	printf("ready\n");
	fflush(stdout);
	for (int i = 0; i < count; i++) {
		int rc = gpiod_line_event_wait(line, &timeout);

		if (rc <= 0)
			return rc < 0 ? -errno : -ETIMEDOUT;
		if (gpiod_line_event_read(line, &ev) < 0)
			return -errno;
		printf("%" PRId64 " %s\n", (int64_t)ev.ts.tv_sec * 1000000000 + ev.ts.tv_nsec,
		       ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE ? "rising" : "falling");
		fflush(stdout);
	}
	return 0;
}

static int hold(struct gpiod_line *line)
{
	char buf[64];

	if (gpiod_line_request_output(line, CONSUMER, 0) < 0)
		return -errno;
	printf("held\n");
	fflush(stdout);
	while (read(STDIN_FILENO, buf, sizeof(buf)) > 0)
		;
	return 0;
}

static int run(struct gpiod_chip *chip, int argc, char **argv)
{
	struct gpiod_line *line;

	if (strcmp(argv[1], "info") == 0)
		return info(chip);
	if (argc < 4)
		return -EINVAL;
	line = find_line(chip, argv[3]);
	if (!line)
		return -ENOENT;
	if (strcmp(argv[1], "out") == 0 && argc > 4)
		return out(line, argc - 4, argv + 4);
	if (strcmp(argv[1], "edges") == 0 && argc == 5)
		return edges(line, atoi(argv[4]));
	if (strcmp(argv[1], "hold") == 0)
		return hold(line);
	return -EINVAL;
}

int main(int argc, char **argv)
{
	struct gpiod_chip *chip;
	int rc;

	if (argc < 3) {
		fprintf(stderr, "usage: gpioprobe info|out|edges|hold CHIP [LINE [ARGS]]\n");
		return 2;
	}
	chip = gpiod_chip_open_lookup(argv[2]);
	if (!chip) {
		fprintf(stderr, "gpioprobe: %s: %s\n", argv[2], strerror(errno));
		return 1;
	}
	rc = run(chip, argc, argv);
	if (rc < 0)
		fprintf(stderr, "gpioprobe: %s %s: %s\n", argv[1], argc > 3 ? argv[3] : "",
			strerror(-rc));
	gpiod_chip_close(chip);
	return rc < 0 ? 1 : 0;
}
