/* SPDX-License-Identifier: MIT */
/*
 * A pool of worker threads for fork-join inside one loop turn: the event
 * loop's thread hands out jobs 0 .. n - 1, takes some itself and returns
 * once every one is done. Workers only run the jobs given (drawing rows
 * of a layer, composing rows of the frame); they never touch a socket, a
 * client or the epoll set, and they block every signal, so SIGTERM is the
 * loop's. The loop's thread waits for the last job on a condition
 * variable, within the turn (a band's wall time is what it waits at
 * most, so nothing needs to reach the epoll set); between runs the
 * workers sleep on another. No busy waiting. Owned by the server.
 */
#ifndef WORKERS_H
#define WORKERS_H

/* The most threads (the loop's included) --threads accepts. */
#define WORKERS_MAX 8u

struct workers;

/*
 * A pool of threads - 1 workers beside the calling thread (threads 1 ..
 * WORKERS_MAX; 1 starts none): NULL on failure.
 */
struct workers *workers_create(unsigned threads);

/* Stop and join every worker (they are idle between runs). NULL-safe. */
void workers_destroy(struct workers *w);

/* Threads that run jobs, the caller's included (1 for NULL). */
unsigned workers_threads(const struct workers *w);

/*
 * Run job(arg, i) once for each i in [0, n), on the calling thread and the
 * workers, whichever is free first; return when all n are done. w NULL or
 * n 1: every job on the calling thread, in order. Not reentrant.
 */
void workers_run(struct workers *w, void (*job)(void *arg, unsigned i), void *arg, unsigned n);

/* The online CPUs, at least 1 and at most cap: --threads' default. */
unsigned workers_default(unsigned cap);

#endif
