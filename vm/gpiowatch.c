/* SPDX-License-Identifier: MIT */
/*
 * The guest's line watcher. About every millisecond it samples gpio-sim's
 * sim_gpioN/value files, the mem backend's header (whether the file is
 * there, frames shown, blanked) and a FIFO of marks from the test script,
 * and prints one line per change, stamped with the CLOCK_MONOTONIC time of
 * its sample in ns and that of the sample before (the change happened
 * in between; both are the same at the first sample):
 *
 *	T PREV NAME 0|1        a line's level
 *	T PREV mem 1           the mem backend's file appeared
 *	T PREV frame N         its frame counter
 *	T PREV blanked 0|1     its blanked flag
 *	T PREV mark TEXT       a line written to the FIFO
 *
 * Every line's level is printed at the first sample. On SIGTERM or SIGINT
 * it prints "T samples N maxgap NS" (the longest time between two
 * samples) and exits.
 * usage: gpiowatch [-m MEMFILE] [-c FIFO] NAME=VALUEFILE...
 */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "backends/mem_format.h"

#define MAX_LINES 16
#define PERIOD_NS 1000000

struct line {
	const char *name;
	int fd;
	int level; /* -1 before the first sample */
};

struct mem {
	const char *path;
	const struct mem_header *h; /* NULL until the file holds a header */
	bool seen;
	int64_t frame;
	int blanked;
};

struct marks {
	int fd;
	char buf[256];
	size_t len;
};

static volatile sig_atomic_t stop;

static void on_signal(int sig)
{
	(void)sig;
	stop = 1;
}

static int64_t now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

/* One sample's time and the one before it. */
struct when {
	int64_t t, prev;
};

#define WHEN_FMT "%" PRId64 " %" PRId64
#define WHEN_ARGS(w) (w).t, (w).prev

static bool sample_line(struct line *l, struct when w)
{
	char c;

	if (pread(l->fd, &c, 1, 0) != 1 || (c != '0' && c != '1'))
		return false;
	if (c - '0' != l->level) {
		l->level = c - '0';
		printf(WHEN_FMT " %s %d\n", WHEN_ARGS(w), l->name, l->level);
	}
	return true;
}

/* Map the header once the file is there and holds one. */
static void mem_open(struct mem *m, struct when w)
{
	struct stat st;
	void *p;
	int fd = open(m->path, O_RDONLY);

	if (fd < 0)
		return;
	if (!m->seen) {
		m->seen = true;
		printf(WHEN_FMT " mem 1\n", WHEN_ARGS(w));
	}
	if (fstat(fd, &st) == 0 && st.st_size >= (off_t)sizeof(struct mem_header)) {
		p = mmap(NULL, sizeof(struct mem_header), PROT_READ, MAP_SHARED, fd, 0);
		if (p != MAP_FAILED)
			m->h = p;
	}
	close(fd);
}

static void sample_mem(struct mem *m, struct when w)
{
	int64_t frame;
	int blanked;

	if (!m->path)
		return;
	if (!m->h)
		mem_open(m, w);
	if (!m->h)
		return;
	frame = (int64_t)__atomic_load_n(&m->h->frame, __ATOMIC_ACQUIRE);
	blanked = (int)__atomic_load_n(&m->h->blanked, __ATOMIC_ACQUIRE);
	if (frame != m->frame) {
		m->frame = frame;
		printf(WHEN_FMT " frame %" PRId64 "\n", WHEN_ARGS(w), frame);
	}
	if (blanked != m->blanked) {
		m->blanked = blanked;
		printf(WHEN_FMT " blanked %d\n", WHEN_ARGS(w), blanked);
	}
}

static void sample_marks(struct marks *k, struct when w)
{
	ssize_t n;
	char *nl;

	if (k->fd < 0)
		return;
	n = read(k->fd, k->buf + k->len, sizeof(k->buf) - 1 - k->len);
	if (n <= 0)
		return;
	k->len += (size_t)n;
	k->buf[k->len] = '\0';
	while ((nl = strchr(k->buf, '\n'))) {
		*nl = '\0';
		printf(WHEN_FMT " mark %s\n", WHEN_ARGS(w), k->buf);
		k->len -= (size_t)(nl + 1 - k->buf);
		memmove(k->buf, nl + 1, k->len + 1);
	}
	if (k->len == sizeof(k->buf) - 1)
		k->len = 0; /* a line too long for a mark: dropped */
}

static int usage(void)
{
	fprintf(stderr, "usage: gpiowatch [-m MEMFILE] [-c FIFO] NAME=VALUEFILE...\n");
	return 2;
}

static int open_line(struct line *l, char *arg)
{
	char *eq = strchr(arg, '=');

	if (!eq || eq == arg)
		return -EINVAL;
	*eq = '\0';
	l->name = arg;
	l->level = -1;
	l->fd = open(eq + 1, O_RDONLY);
	if (l->fd < 0) {
		fprintf(stderr, "gpiowatch: %s: %s\n", eq + 1, strerror(errno));
		return -errno;
	}
	return 0;
}

int main(int argc, char **argv)
{
	struct line lines[MAX_LINES];
	struct mem mem = { .frame = -1, .blanked = -1 };
	struct marks marks = { .fd = -1 };
	size_t nlines = 0, samples = 0;
	int64_t last = 0, maxgap = 0;
	struct timespec next;
	int opt;

	while ((opt = getopt(argc, argv, "m:c:")) != -1) {
		if (opt == 'm')
			mem.path = optarg;
		else if (opt == 'c')
			marks.fd = open(optarg, O_RDONLY | O_NONBLOCK);
		else
			return usage();
	}
	for (int i = optind; i < argc; i++) {
		if (nlines == MAX_LINES || open_line(&lines[nlines], argv[i]) < 0)
			return usage();
		nlines++;
	}
	signal(SIGTERM, on_signal);
	signal(SIGINT, on_signal);
	clock_gettime(CLOCK_MONOTONIC, &next);
	while (!stop) {
		int64_t t = now_ns();
		struct when w = { .t = t, .prev = last ? last : t };

		if (last && t - last > maxgap)
			maxgap = t - last;
		last = t;
		samples++;
		sample_mem(&mem, w);
		for (size_t i = 0; i < nlines; i++) {
			if (!sample_line(&lines[i], w)) {
				fprintf(stderr, "gpiowatch: cannot read %s\n", lines[i].name);
				return 1;
			}
		}
		sample_marks(&marks, w);
		fflush(stdout);
		next.tv_nsec += PERIOD_NS;
		if (next.tv_nsec >= 1000000000) {
			next.tv_nsec -= 1000000000;
			next.tv_sec++;
		}
		/* Fallen behind (a slow guest): start the period from now. */
		if ((int64_t)next.tv_sec * 1000000000 + next.tv_nsec < now_ns())
			clock_gettime(CLOCK_MONOTONIC, &next);
		clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
	}
	printf("%" PRId64 " %" PRId64 " samples %zu maxgap %" PRId64 "\n", last, last, samples,
	       maxgap);
	return 0;
}
