/* SPDX-License-Identifier: MIT */
/*
 * A tiny test harness. A test program defines test functions and calls
 * RUN(fn) for each from main, then returns check_done(). Each test prints
 * "ok - name" or "not ok - name" followed by the failed checks; tests/run
 * counts those lines over all test programs.
 *
 * CHECK_TIME is a CHECK of a time bound (a wall-clock or CPU time the test
 * measured). A test whose only failures are time bounds runs again, up to
 * CHECK_TIME_TRIES times in all, and fails if the last try misses one too:
 * a daemon that is slow misses every try, a host that stalled the test once
 * (other jobs on a shared machine) does not fail it.
 */
#ifndef TESTS_CHECK_H
#define TESTS_CHECK_H

#include <stdio.h>

static int check_test_failed;
static int check_failures;
/* A time bound missed in this try, and whether this try is the last one. */
static int check_time_missed;
static int check_time_last = 1;

#define CHECK_TIME_TRIES 3

#define CHECK(cond, ...) do { \
	if (!(cond)) { \
		check_test_failed = 1; \
		fprintf(stdout, "#   %s:%d: CHECK(%s) failed: ", __FILE__, __LINE__, #cond); \
		fprintf(stdout, __VA_ARGS__); \
		fputc('\n', stdout); \
	} \
} while (0)

#define CHECK_TIME(cond, ...) do { \
	if (!(cond)) { \
		if (check_time_last) \
			check_test_failed = 1; \
		check_time_missed = 1; \
		fprintf(stdout, "#   %s:%d: CHECK_TIME(%s) %s: ", __FILE__, __LINE__, #cond, \
			check_time_last ? "failed" : "missed"); \
		fprintf(stdout, __VA_ARGS__); \
		fputc('\n', stdout); \
	} \
} while (0)

#define RUN(fn) RUN_NAMED(fn(), #fn)

/*
 * RUN of the expression call, reported as the test name; again while only
 * time bounds failed, CHECK_TIME_TRIES tries in all.
 */
#define RUN_NAMED(call, name) do { \
	check_test_failed = 0; \
	for (int check_try = 1;; check_try++) { \
		check_time_missed = 0; \
		check_time_last = check_try == CHECK_TIME_TRIES; \
		call; \
		if (check_test_failed || !check_time_missed || check_time_last) \
			break; \
		fprintf(stdout, "# %s: a time bound missed in try %d of %d, so once more\n", \
			name, check_try, CHECK_TIME_TRIES); \
	} \
	check_time_last = 1; \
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
