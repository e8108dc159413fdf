/* SPDX-License-Identifier: MIT */
/*
 * The harness's own rule for time bounds (tests/check.h): a test whose only
 * failures are CHECK_TIMEs runs again, CHECK_TIME_TRIES tries in all, and
 * fails when the last misses too; any other failed CHECK ends it at once.
 * Each case runs in a child whose output is read back here.
 */
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../check.h"

/* Which case the child runs, and how many times it was entered. */
static int tries;
static int late_tries; /* the first late_tries tries miss their time bound */
static int wrong_try;  /* the try whose plain CHECK fails (0: none) */

static void timed_case(void)
{
	tries++;
	CHECK(tries != wrong_try, "a plain failure in try %d", tries);
	CHECK_TIME(tries > late_tries, "late in try %d", tries);
}

/*
 * Run timed_case under RUN in a child: its output in out, its exit status
 * returned (-1 when it could not run).
 */
static int run_case(int late, int wrong, char *out, size_t cap)
{
	int pipefd[2], status = -1;
	size_t len = 0;
	ssize_t n;
	pid_t pid;

	if (pipe(pipefd) < 0)
		return -1;
	pid = fork();
	if (pid == 0) {
		dup2(pipefd[1], STDOUT_FILENO);
		close(pipefd[0]);
		late_tries = late;
		wrong_try = wrong;
		RUN(timed_case);
		printf("# entered %d\n", tries);
		fflush(stdout);
		_exit(check_done());
	}
	close(pipefd[1]);
	while (len + 1 < cap && (n = read(pipefd[0], out + len, cap - 1 - len)) > 0)
		len += (size_t)n;
	out[len] = '\0';
	close(pipefd[0]);
	if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status))
		return -1;
	return WEXITSTATUS(status);
}

/* The child's output on one line, for a CHECK's message (tests/run reads lines). */
static const char *told(const char *out)
{
	static char line[4096];
	size_t i;

	for (i = 0; out[i] && i + 1 < sizeof(line); i++)
		line[i] = out[i] == '\n' ? '|' : out[i];
	line[i] = '\0';
	return line;
}

/* The number of tries the child's output reports, -1 when it reports none. */
static int entered(const char *out)
{
	const char *at = strstr(out, "# entered ");

	return at ? atoi(at + strlen("# entered ")) : -1;
}

static void on_time_passes_in_one_try(void)
{
	char out[4096];

	CHECK(run_case(0, 0, out, sizeof(out)) == 0, "exit status: %s", told(out));
	CHECK(strstr(out, "ok - timed_case\n") == out, "not ok: %s", told(out));
	CHECK(entered(out) == 1, "%d tries: %s", entered(out), told(out));
}

static void late_then_on_time_passes(void)
{
	char out[4096];

	for (int late = 1; late < CHECK_TIME_TRIES; late++) {
		CHECK(run_case(late, 0, out, sizeof(out)) == 0, "late %d: exit status: %s", late,
		      told(out));
		CHECK(strstr(out, "\nok - timed_case\n") != NULL && !strstr(out, "not ok"),
		      "late %d: %s", late, told(out));
		CHECK(entered(out) == late + 1, "late %d: %d tries", late, entered(out));
		CHECK(strstr(out, "CHECK_TIME(tries > late_tries) missed") != NULL, "late %d: %s",
		      late, told(out));
	}
}

static void late_in_every_try_fails(void)
{
	char out[4096];

	CHECK(run_case(CHECK_TIME_TRIES, 0, out, sizeof(out)) == 1, "exit status: %s", told(out));
	CHECK(strstr(out, "\nnot ok - timed_case\n") != NULL, "%s", told(out));
	CHECK(entered(out) == CHECK_TIME_TRIES, "%d tries", entered(out));
	CHECK(strstr(out, "CHECK_TIME(tries > late_tries) failed") != NULL, "%s", told(out));
}

/* A wrong result is never tried again, whether or not a time bound missed with it. */
static void a_plain_failure_is_not_tried_again(void)
{
	char out[4096];

	CHECK(run_case(0, 1, out, sizeof(out)) == 1, "exit status: %s", told(out));
	CHECK(entered(out) == 1, "%d tries after a plain failure", entered(out));
	CHECK(run_case(CHECK_TIME_TRIES, 1, out, sizeof(out)) == 1, "exit status: %s", told(out));
	CHECK(entered(out) == 1, "%d tries after a plain and a time failure", entered(out));
	CHECK(run_case(1, 2, out, sizeof(out)) == 1, "exit status: %s", told(out));
	CHECK(entered(out) == 2 && strstr(out, "\nnot ok - timed_case\n") != NULL,
	      "a plain failure in the second try: %d tries: %s", entered(out), told(out));
}

int main(void)
{
	RUN(on_time_passes_in_one_try);
	RUN(late_then_on_time_passes);
	RUN(late_in_every_try_fails);
	RUN(a_plain_failure_is_not_tried_again);
	return check_done();
}
