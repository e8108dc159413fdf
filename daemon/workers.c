/* SPDX-License-Identifier: MIT */
/* Worker threads: fork-join of a turn's jobs under one lock, idle on a condition variable. */
#include <malloc.h>
#include <pthread.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

#include "workers.h"

struct workers {
	pthread_mutex_t lock;
	pthread_cond_t wake; /* a run began, or stop */
	pthread_cond_t idle; /* the last job of a run is done */
	pthread_t thread[WORKERS_MAX];
	unsigned started;     /* workers running */
	uint64_t generation;  /* runs begun */
	bool stop;
	void (*job)(void *arg, unsigned i);
	void *arg;
	unsigned next, n, done; /* the run's next job to take, its jobs, those done */
};

/* Take and run the current run's jobs until none is left; called and returns locked. */
static void run_jobs(struct workers *w)
{
	while (w->next < w->n) {
		unsigned i = w->next++;
		void (*job)(void *, unsigned) = w->job;
		void *arg = w->arg;

		pthread_mutex_unlock(&w->lock);
		job(arg, i);
		pthread_mutex_lock(&w->lock);
		if (++w->done == w->n)
			pthread_cond_signal(&w->idle);
	}
}

static void *worker_main(void *data)
{
	struct workers *w = data;
	uint64_t seen = 0;

	pthread_mutex_lock(&w->lock);
	for (;;) {
		while (!w->stop && w->generation == seen)
			pthread_cond_wait(&w->wake, &w->lock);
		if (w->stop)
			break;
		seen = w->generation;
		run_jobs(w);
	}
	pthread_mutex_unlock(&w->lock);
	return NULL;
}

struct workers *workers_create(unsigned threads)
{
	struct workers *w;
	sigset_t all, old;

	if (threads < 1 || threads > WORKERS_MAX)
		return NULL;
	/*
	 * One malloc arena for every thread: the workers allocate only their
	 * contexts' scratch, and freed there it goes back to the system with
	 * the loop's malloc_trim like the rest (an arena of a worker's own
	 * kept hundreds of KiB more).
	 */
	if (threads > 1)
		mallopt(M_ARENA_MAX, 1);
	w = calloc(1, sizeof(*w));
	if (!w)
		return NULL;
	if (pthread_mutex_init(&w->lock, NULL) || pthread_cond_init(&w->wake, NULL) ||
	    pthread_cond_init(&w->idle, NULL)) {
		free(w);
		return NULL;
	}
	/* the workers block every signal: SIGTERM and SIGINT stay the loop's signalfd's */
	sigfillset(&all);
	pthread_sigmask(SIG_SETMASK, &all, &old);
	while (w->started < threads - 1 &&
	       pthread_create(&w->thread[w->started], NULL, worker_main, w) == 0)
		w->started++;
	pthread_sigmask(SIG_SETMASK, &old, NULL);
	if (w->started < threads - 1) {
		workers_destroy(w);
		return NULL;
	}
	return w;
}

void workers_destroy(struct workers *w)
{
	if (!w)
		return;
	pthread_mutex_lock(&w->lock);
	w->stop = true;
	pthread_cond_broadcast(&w->wake);
	pthread_mutex_unlock(&w->lock);
	for (unsigned i = 0; i < w->started; i++)
		pthread_join(w->thread[i], NULL);
	pthread_cond_destroy(&w->idle);
	pthread_cond_destroy(&w->wake);
	pthread_mutex_destroy(&w->lock);
	free(w);
}

unsigned workers_threads(const struct workers *w)
{
	return w ? w->started + 1 : 1;
}

void workers_run(struct workers *w, void (*job)(void *arg, unsigned i), void *arg, unsigned n)
{
	if (!w || !w->started || n <= 1) {
		for (unsigned i = 0; i < n; i++)
			job(arg, i);
		return;
	}
	pthread_mutex_lock(&w->lock);
	w->job = job;
	w->arg = arg;
	w->next = w->done = 0;
	w->n = n;
	w->generation++;
	pthread_cond_broadcast(&w->wake);
	run_jobs(w);
	while (w->done < w->n)
		pthread_cond_wait(&w->idle, &w->lock);
	w->n = 0;
	pthread_mutex_unlock(&w->lock);
}

unsigned workers_default(unsigned cap)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);

	if (n < 1)
		return 1;
	return (unsigned)n < cap ? (unsigned)n : cap;
}
