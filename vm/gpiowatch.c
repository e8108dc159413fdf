/* SPDX-License-Identifier: MIT */
/*
 * The guest's line watcher. About every millisecond it samples gpio-sim's
 * sim_gpioN/value files, the mem backend's header (whether the file is
 * there, frames shown, blanked) and a FIFO of marks from the test script,
 * and prints one line per change:
 *
 *	T PREV NAME 0|1        a line's level
 *	T PREV mem 1           the mem backend's file appeared
 *	T PREV frame N         its frame counter
 *	T PREV blanked 0|1     its blanked flag
 *	T PREV mark TEXT       a line written to the FIFO
 *
 * The change happened between PREV, when the sample before this one
 * began, and T, when this one ended (CLOCK_MONOTONIC ns; a sample's reads
 * may be preempted, so neither end alone bounds them). At the first sample
 * every line's level is printed, PREV being when that sample began. On
 * SIGTERM or SIGINT it prints "T T samples N maxgap NS" (the longest time
 * between the starts of two samples) and exits.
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
	int level; /* as last printed; -1 before the first sample */
	int read;  /* as this sample read it */
};

struct mem {
	const char *path;
	const struct mem_header *h; /* NULL until the file holds a header */
	bool seen, seen_read;
	int64_t frame, frame_read;
	int blanked, blanked_read;
};

struct marks {
	int fd;
	char buf[256];
	size_t len;
};

/* This sample's end and the previous one's start. */
struct when {
	int64_t t, prev;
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

static void report(struct when w, const char *name, int64_t value)
{
	printf("%" PRId64 " %" PRId64 " %s %" PRId64 "\n", w.t, w.prev, name, value);
}

static bool read_line(struct line *l)
{
	char c;

	if (pread(l->fd, &c, 1, 0) != 1 || (c != '0' && c != '1'))
		return false;
	l->read = c - '0';
	return true;
}

/* Map the header once the file is there and holds one. */
static void mem_open(struct mem *m)
{
	struct stat st;
	void *p;
	int fd = open(m->path, O_RDONLY);

	if (fd < 0)
		return;
	m->seen_read = true;
	if (fstat(fd, &st) == 0 && st.st_size >= (off_t)sizeof(struct mem_header)) {
		p = mmap(NULL, sizeof(struct mem_header), PROT_READ, MAP_SHARED, fd, 0);
		if (p != MAP_FAILED)
			m->h = p;
	}
	close(fd);
}

static void read_mem(struct mem *m)
{
	if (!m->path)
		return;
	if (!m->h)
		mem_open(m);
	if (!m->h)
		return;
	m->frame_read = (int64_t)__atomic_load_n(&m->h->frame, __ATOMIC_ACQUIRE);
	m->blanked_read = (int)__atomic_load_n(&m->h->blanked, __ATOMIC_ACQUIRE);
}

static void report_mem(struct mem *m, struct when w)
{
	if (m->seen_read && !m->seen) {
		m->seen = true;
		report(w, "mem", 1);
	}
	if (!m->h)
		return;
	if (m->frame_read != m->frame) {
		m->frame = m->frame_read;
		report(w, "frame", m->frame);
	}
	if (m->blanked_read != m->blanked) {
		m->blanked = m->blanked_read;
		report(w, "blanked", m->blanked);
	}
}

static void read_marks(struct marks *k)
{
	ssize_t n;

	if (k->fd < 0)
		return;
	n = read(k->fd, k->buf + k->len, sizeof(k->buf) - 1 - k->len);
	if (n > 0)
		k->len += (size_t)n;
}

static void report_marks(struct marks *k, struct when w)
{
	char *nl;

	k->buf[k->len] = '\0';
	while ((nl = strchr(k->buf, '\n'))) {
		*nl = '\0';
		printf("%" PRId64 " %" PRId64 " mark %s\n", w.t, w.prev, k->buf);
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
	struct mem mem = {.frame = -1, .blanked = -1};
	struct marks marks = {.fd = -1};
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
		struct when w = {.prev = last ? last : t};

		if (last && t - last > maxgap)
			maxgap = t - last;
		last = t;
		samples++;
		read_mem(&mem);
		for (size_t i = 0; i < nlines; i++) {
			if (!read_line(&lines[i])) {
				fprintf(stderr, "gpiowatch: cannot read %s\n", lines[i].name);
				return 1;
			}
		}
		read_marks(&marks);
		w.t = now_ns();
		report_mem(&mem, w);
		for (size_t i = 0; i < nlines; i++) {
			if (lines[i].read != lines[i].level) {
				lines[i].level = lines[i].read;
				report(w, lines[i].name, lines[i].level);
			}
		}
		report_marks(&marks, w);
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
