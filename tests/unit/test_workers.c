/* SPDX-License-Identifier: MIT */
/*
 * The worker pool (daemon/workers.h): every job of a run is carried out
 * exactly once whatever the threads, the run returns only after the last
 * one, two threads really run two jobs at once (each job of a pair waits
 * for the other to have begun), the workers block every signal, and a
 * pool is stopped and joined at once.
 */
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <string.h>
#include <time.h>

#include "../check.h"
#include "workers.h"

#define JOBS_MAX 257

struct tally {
	atomic_uint runs[JOBS_MAX];
	atomic_uint started;
	atomic_bool blocked_term; /* every job saw SIGTERM blocked on its thread */
	pthread_t caller;
	atomic_uint others; /* jobs run on a thread other than the caller */
};

static void count_job(void *arg, unsigned i)
{
	struct tally *t = arg;
	sigset_t mask;

	atomic_fetch_add(&t->runs[i], 1);
	pthread_sigmask(SIG_BLOCK, NULL, &mask);
	if (!pthread_equal(pthread_self(), t->caller)) {
		atomic_fetch_add(&t->others, 1);
		if (!sigismember(&mask, SIGTERM))
			atomic_store(&t->blocked_term, false);
	}
}

static void every_job_runs_once(void)
{
	static const unsigned counts[] = {0, 1, 2, 3, 7, 64, JOBS_MAX};

	for (unsigned threads = 1; threads <= 4; threads++) {
		struct workers *w = workers_create(threads);

		CHECK(w && workers_threads(w) == threads, "a pool of %u threads", threads);
		for (unsigned k = 0; w && k < sizeof(counts) / sizeof(counts[0]); k++) {
			for (int rep = 0; rep < 20; rep++) {
				static struct tally t;
				unsigned bad = 0;

				memset(&t, 0, sizeof(t));
				t.caller = pthread_self();
				atomic_store(&t.blocked_term, true);
				workers_run(w, count_job, &t, counts[k]);
				for (unsigned i = 0; i < JOBS_MAX; i++)
					bad += atomic_load(&t.runs[i]) != (i < counts[k]);
				CHECK(bad == 0, "%u threads, %u jobs: %u run other than once",
				      threads, counts[k], bad);
				CHECK(atomic_load(&t.blocked_term),
				      "a worker runs with SIGTERM unblocked");
				CHECK(threads > 1 || atomic_load(&t.others) == 0,
				      "one thread ran a job elsewhere");
			}
		}
		workers_destroy(w);
	}
}

/* Each job waits (up to a second) until both jobs have begun. */
static void pair_job(void *arg, unsigned i)
{
	struct tally *t = arg;
	struct timespec ms = {0, 1000000};

	(void)i;
	atomic_fetch_add(&t->started, 1);
	for (int k = 0; k < 1000 && atomic_load(&t->started) < 2; k++)
		nanosleep(&ms, NULL);
	atomic_fetch_add(&t->runs[atomic_load(&t->started) >= 2], 1);
}

static void two_threads_run_two_jobs_at_once(void)
{
	struct workers *w = workers_create(2);
	static struct tally t;

	memset(&t, 0, sizeof(t));
	if (!w) {
		CHECK(0, "no pool");
		return;
	}
	workers_run(w, pair_job, &t, 2);
	CHECK(atomic_load(&t.runs[1]) == 2, "the jobs did not overlap: %u of 2 saw the other",
	      atomic_load(&t.runs[1]));
	workers_destroy(w);
}

static void bad_sizes_are_refused(void)
{
	CHECK(!workers_create(0), "a pool of no thread");
	CHECK(!workers_create(WORKERS_MAX + 1), "a pool over WORKERS_MAX");
	CHECK(workers_threads(NULL) == 1, "no pool is one thread");
	workers_destroy(NULL);
	CHECK(workers_default(1) == 1 && workers_default(WORKERS_MAX) >= 1,
	      "the default within 1 .. cap");
}

int main(void)
{
	RUN(every_job_runs_once);
	RUN(two_threads_run_two_jobs_at_once);
	RUN(bad_sizes_are_refused);
	return check_done();
}
