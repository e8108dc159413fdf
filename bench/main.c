/* SPDX-License-Identifier: MIT */
/*
 * rasterbench: the rasterizer's benchmark.
 *
 *   rasterbench [--quick] [--reps N] [--csv FILE]
 *               [accuracy|compare|scaling|tessellate|mesh|blend|texture|cost|motion|target|accum|flood|threads|text]...
 *
 * Runs the named parts in order (all of them when none is named) and exits
 * non-zero when a part could not run; missed targets are reported with
 * pass=no, not by the exit status.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"

struct part {
	const char *name;
	int (*run)(const struct bench_opts *o);
};

static const struct part parts[] = {
	{"accuracy", bench_accuracy},
	{"compare", bench_compare},
	{"scaling", bench_scaling},
	{"tessellate", bench_tessellate},
	{"mesh", bench_mesh},
	{"blend", bench_blend},
	{"texture", bench_texture},
	{"cost", bench_cost},
	{"motion", bench_motion},
	{"target", bench_target},
	{"accum", bench_accum},
	{"flood", bench_flood},
	{"threads", bench_threads},
#ifdef HAVE_TEXT
	{"text", bench_text},
#endif
};

#define NPARTS (sizeof(parts) / sizeof(parts[0]))

static int usage(void)
{
	fprintf(stderr, "usage: rasterbench [--quick] [--reps N] [--csv FILE] "
			"[accuracy|compare|scaling|tessellate|mesh|blend|texture|cost|motion|target|accum|"
			"flood|threads|text]...\n");
	return 2;
}

static const struct part *find_part(const char *name)
{
	for (size_t i = 0; i < NPARTS; i++)
		if (!strcmp(parts[i].name, name))
			return &parts[i];
	return NULL;
}

static int run_part(const struct part *p, const struct bench_opts *o)
{
	int err = p->run(o);

	fflush(stdout);
	if (err)
		fprintf(stderr, "rasterbench: %s: %s\n", p->name, strerror(-err));
	return err;
}

int main(int argc, char **argv)
{
	struct bench_opts o = {false, 0, NULL};
	const struct part *todo[16];
	size_t ntodo = 0;
	int failed = 0;

	for (int i = 1; i < argc; i++) {
		if (!strcmp(argv[i], "--quick"))
			o.quick = true;
		else if (!strcmp(argv[i], "--reps") && i + 1 < argc)
			o.reps = (unsigned)strtoul(argv[++i], NULL, 10);
		else if (!strcmp(argv[i], "--csv") && i + 1 < argc)
			o.csv = argv[++i];
		else if (find_part(argv[i]) && ntodo < 16)
			todo[ntodo++] = find_part(argv[i]);
		else
			return usage();
	}
	if (!o.reps)
		o.reps = o.quick ? 5 : 9;
	if (!ntodo)
		for (size_t i = 0; i < NPARTS; i++)
			todo[ntodo++] = &parts[i];
	for (size_t i = 0; i < ntodo; i++)
		failed |= run_part(todo[i], &o) != 0;
	return failed;
}
