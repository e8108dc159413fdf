/* SPDX-License-Identifier: MIT */
/*
 * A tiny test harness. A test program defines test functions and calls
 * RUN(fn) for each from main, then returns check_done(). Each test prints
 * "ok - name" or "not ok - name" followed by the failed checks; tests/run
 * counts those lines over all test programs.
 */
#ifndef TESTS_CHECK_H
#define TESTS_CHECK_H

#include <stdio.h>

static int check_test_failed;
static int check_failures;

#define CHECK(cond, ...) do { \
	if (!(cond)) { \
		check_test_failed = 1; \
		fprintf(stdout, "#   %s:%d: CHECK(%s) failed: ", __FILE__, __LINE__, #cond); \
		fprintf(stdout, __VA_ARGS__); \
		fputc('\n', stdout); \
	} \
} while (0)

#define RUN(fn) RUN_NAMED(fn(), #fn)

/* RUN of the expression call, reported as the test name. */
#define RUN_NAMED(call, name) do { \
	check_test_failed = 0; \
	call; \
	check_failures += check_test_failed; \
	fprintf(stdout, "%s - %s\n", check_test_failed ? "not ok" : "ok", name); \
	fflush(stdout); \
} while (0)

/* Failed if a test failed, or a CHECK outside any RUN (say, after the last) did. */
static inline int check_done(void)
{
	return check_failures || check_test_failed ? 1 : 0;
}

#endif
