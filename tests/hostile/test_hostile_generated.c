// SPDX-License-Identifier: MIT
/*
 * Generated adversarial legal requests (tests/hostile/gen.c) against the
 * real daemon on its default output (mem, 800x480), one attacker client
 * per request, with a well-behaved client presenting frames beside them
 * all (a child process). Each request must leave the other client's
 * slowest frame within its bound, a new client welcomed promptly, and the
 * attacker answered (drawn, or refused with LIMIT) within ANSWER_MS; over
 * the whole run the other client's p99 must hold, and the daemon's RSS
 * must come back to idle. A failure names the seed, the request's index,
 * its family and its parameters; tests/hostile/README.md says how to
 * replay it.
 *
 *   RASTERD_GEN_SEED=N     the seed (default GEN_DEFAULT_SEED)
 *   RASTERD_GEN_SECONDS=S  how long to generate (default GEN_DEFAULT_SECONDS)
 *   RASTERD_GEN_REQUEST=I  only request I of the seed
 *   RASTERD_GEN_VERBOSE=1  every request told, not only the failed ones
 *   test_hostile_generated --corpus DIR SEED COUNT
 *                          write requests 0 .. COUNT-1 of SEED, each after
 *                          a HELLO, as fuzz_conn inputs into DIR
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <unistd.h>

#include "attack.h"
#include "check.h"
#include "gen.h"
#include "probe.h"

#define W 800
#define H 480
/* The bounds, in ms, without ASan or valgrind: per request, then over the run. */
#define FRAME_MAX_MS 250.0
#define WELCOME_MS 250.0
#define ANSWER_MS 15000.0
#define FRAME_P99_MS 100.0
/* Memory the daemon may keep after the run, over its idle RSS. */
#define RSS_SLACK_KB (8 << 10)
#define GEN_DEFAULT_SEED 1
#define GEN_DEFAULT_SECONDS 20.0
/* The failed requests told in full; the rest are counted. */
#define GEN_MAX_TOLD 20
/* fuzz_conn's output (fuzz/fuzz_conn.c). */
#define FUZZ_W 64
#define FUZZ_H 48

static struct daemon d;

/* What the requests of one family met. */
struct family_stats {
	uint32_t requests, refused, failed;
	double frame_ms, answer_ms; /* the slowest */
	uint64_t frame_index, answer_index;
};

struct run {
	uint64_t seed;
	struct watch w;
	struct gen_request r;
	struct family_stats family[GEN_FAMILY_COUNT];
	uint32_t requests, failed;
	bool stopped; /* the other client's frames stopped: nothing after counts */
	double welcome_ms;
	bool verbose; /* every request told */
};

static double env_double(const char *name, double fallback)
{
	const char *v = getenv(name);

	return v && *v ? strtod(v, NULL) : fallback;
}

static void note(struct run *run, uint64_t index, const struct attack_answer *a, double frame_ms,
		 bool failed)
{
	struct family_stats *f = &run->family[run->r.family];

	f->requests++;
	f->refused += a->errors > 0;
	f->failed += failed;
	if (frame_ms > f->frame_ms) {
		f->frame_ms = frame_ms;
		f->frame_index = index;
	}
	if (a->ms > f->answer_ms) {
		f->answer_ms = a->ms;
		f->answer_index = index;
	}
	run->requests++;
	run->failed += failed;
}

/* Add "; text" to the problems of a request. */
__attribute__((format(printf, 3, 4))) static void problem(char *buf, size_t size, const char *fmt,
							  ...)
{
	size_t len = strlen(buf);
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf + len, size - len, fmt, ap);
	va_end(ap);
}

/*
 * Send the request's bytes; the memfd it names (gen.h) made here, sparse
 * and sealed, and passed with its TEXTURE_MEMFD: 0 or -1.
 */
static int send_request(struct client *c, const struct gen_request *r)
{
	union {
		struct cmsghdr h;
		char buf[CMSG_SPACE(sizeof(int))];
	} ctl;
	struct iovec iov;
	struct msghdr m = {.msg_iov = &iov, .msg_iovlen = 1};
	size_t at = (size_t)r->memfd_at;
	struct cmsghdr *h;
	ssize_t n;
	int fd, ret = -1;

	if (r->memfd_at < 0)
		return client_send_raw(c, r->bytes, r->len);
	fd = memfd_create("rasterd-gen", MFD_CLOEXEC | MFD_ALLOW_SEALING);
	if (fd < 0 || ftruncate(fd, (off_t)r->memfd_size) < 0 ||
	    fcntl(fd, F_ADD_SEALS, r->memfd_seals) < 0 || client_send_raw(c, r->bytes, at) < 0)
		goto out;
	memset(&ctl, 0, sizeof(ctl));
	iov = (struct iovec){r->bytes + at, r->len - at};
	m.msg_control = ctl.buf;
	m.msg_controllen = sizeof(ctl.buf);
	h = CMSG_FIRSTHDR(&m);
	*h = (struct cmsghdr){.cmsg_len = CMSG_LEN(sizeof(int)), .cmsg_level = SOL_SOCKET,
			      .cmsg_type = SCM_RIGHTS};
	memcpy(CMSG_DATA(h), &fd, sizeof(fd));
	n = sendmsg(c->fd, &m, MSG_NOSIGNAL);
	if (n > 0)
		ret = client_send_raw(c, r->bytes + at + n, r->len - at - (size_t)n);
out:
	if (fd >= 0)
		close(fd);
	return ret;
}

/* What one try of a request met: problems of time and of anything else. */
struct attempt {
	struct attack_answer a;
	double frame;
	bool watched;
	char late[256], wrong[512];
};

/* The run's current request sent by a new attacker and measured: 0, or -1 when it was not sent. */
static int attack_try(struct run *run, struct attempt *t)
{
	struct client *c = client_open(&d);
	double welcome;
	int answered;

	memset(t, 0, sizeof(*t));
	if (!c || send_request(c, &run->r) < 0) {
		client_close(c);
		return -1;
	}
	welcome = attack_welcome_ms(&d);
	answered = attack_answered(c, (int)attack_scaled(ANSWER_MS), &t->a);
	client_close(c);
	t->watched = watch_window(&run->w, &t->frame) == 0;
	if (answered < 0)
		problem(t->wrong, sizeof(t->wrong), "; no SYNC_DONE within %.0f ms (bound %.0f)",
			t->a.ms, attack_scaled(ANSWER_MS));
	if (t->a.other_code)
		problem(t->wrong, sizeof(t->wrong), "; refused with %s, not LIMIT",
			proto_error_name(t->a.other_code));
	if (!t->watched)
		problem(t->wrong, sizeof(t->wrong),
			"; the other client's frames stopped (the run ends here)");
	else if (t->frame > attack_scaled(FRAME_MAX_MS))
		problem(t->late, sizeof(t->late), "; the other client's frame took %.1f ms > %.0f",
			t->frame, attack_scaled(FRAME_MAX_MS));
	if (welcome < 0)
		problem(t->wrong, sizeof(t->wrong), "; a new client was not welcomed");
	else if (welcome > attack_scaled(WELCOME_MS))
		problem(t->late, sizeof(t->late), "; a new client's WELCOME took %.1f ms > %.0f",
			welcome, attack_scaled(WELCOME_MS));
	if (welcome > run->welcome_ms)
		run->welcome_ms = welcome;
	return 0;
}

/*
 * Request index of the run's seed, by a new attacker and measured; again
 * while only its times missed their bounds, CHECK_TIME_TRIES tries in all.
 */
static void attack_one(struct run *run, uint64_t index)
{
	struct attempt t;
	char told[sizeof(t.wrong) + sizeof(t.late)];
	int tries = 0;

	if (gen_request(&run->r, run->seed, index, W, H) < 0) {
		CHECK(0, "seed %llu request %llu: the generator failed",
		      (unsigned long long)run->seed, (unsigned long long)index);
		return;
	}
	do {
		if (attack_try(run, &t) < 0) {
			CHECK(0, "seed %llu request %llu: attacker not welcomed or cut off",
			      (unsigned long long)run->seed, (unsigned long long)index);
			return;
		}
		if (t.late[0] && !t.wrong[0] && tries + 1 < CHECK_TIME_TRIES)
			printf("#   seed %llu request %llu: %s, so once more\n",
			       (unsigned long long)run->seed, (unsigned long long)index,
			       t.late + 2);
	} while (t.late[0] && !t.wrong[0] && ++tries < CHECK_TIME_TRIES);
	snprintf(told, sizeof(told), "%s%s", t.wrong, t.late);
	note(run, index, &t.a, t.frame, told[0] != '\0');
	run->stopped = !t.watched;
	if ((told[0] && run->failed <= GEN_MAX_TOLD) || run->verbose)
		printf("#   seed %llu request %llu (%s%s%s; answered in %.0f ms, other frame %.1f "
		       "ms): %s\n",
		       (unsigned long long)run->seed, (unsigned long long)index, run->r.what,
		       t.a.errors ? ", ERROR " : "", t.a.errors ? t.a.first_text : "", t.a.ms,
		       t.frame, told[0] ? told + 2 : "ok");
	/* Its times were tried CHECK_TIME_TRIES times already: a plain CHECK. */
	CHECK(!told[0], "seed %llu request %llu: %s", (unsigned long long)run->seed,
	      (unsigned long long)index, gen_family_name(run->r.family));
}

static void print_stats(const struct run *run)
{
	for (int i = 0; i < GEN_FAMILY_COUNT; i++) {
		const struct family_stats *f = &run->family[i];

		if (!f->requests)
			continue;
		printf("# %-16s %5u requests, %5u refused, %u failed; slowest other frame %.1f ms "
		       "(request %llu), slowest answer %.0f ms (request %llu)\n",
		       gen_family_name(i), f->requests, f->refused, f->failed, f->frame_ms,
		       (unsigned long long)f->frame_index, f->answer_ms,
		       (unsigned long long)f->answer_index);
	}
}

/* The daemon's RSS against idle (the watch still on), then the watch's figures over the run. */
static void run_finish(struct run *run, long idle_kb)
{
	long kb = attack_rss_after_kb(&d);
	struct watch_result wr;
	int ret = watch_finish(&run->w, &wr);

	print_stats(run);
	printf("# %u requests, %u failed; other client %u frames, p99 %.1f ms, max %.1f ms; "
	       "slowest WELCOME %.1f ms\n",
	       run->requests, run->failed, wr.frames, wr.p99_ms, wr.max_ms, run->welcome_ms);
	CHECK(ret == 0, "the other client's frames stopped (%u frames, %u failed)", wr.frames,
	      wr.failed);
	CHECK_TIME(wr.p99_ms <= attack_scaled(FRAME_P99_MS),
		   "seed %llu: other client's p99 %.1f ms > %.0f ms", (unsigned long long)run->seed,
		   wr.p99_ms, attack_scaled(FRAME_P99_MS));
	if (kb < 0)
		return;
	printf("# RSS %ld kB after, idle %ld kB\n", kb, idle_kb);
	CHECK(kb <= idle_kb + RSS_SLACK_KB, "seed %llu: RSS %ld kB, idle %ld kB",
	      (unsigned long long)run->seed, kb, idle_kb);
}

/*
 * Requests first .. first + count - 1 of seed, for secs at most, each by
 * an attacker of its own, the watch beside them all.
 */
static void run_seed(uint64_t seed, uint64_t first, uint64_t count, double secs)
{
	static struct run run;
	double end = attack_now_ms() + secs * 1e3;
	long idle_kb;

	memset(&run, 0, sizeof(run));
	run.seed = seed;
	run.verbose = env_double("RASTERD_GEN_VERBOSE", 0) != 0;
	if (watch_start(&run.w, &d) < 0) {
		CHECK(0, "the watch did not start");
		return;
	}
	idle_kb = proc_rss_kb(d.pid); /* with the watch's layer */
	for (uint64_t i = first; i - first < count && !run.stopped && attack_now_ms() < end; i++)
		attack_one(&run, i);
	gen_request_finish(&run.r);
	run_finish(&run, idle_kb);
}

/* Requests of the seed for the seconds given, or the one request asked for. */
static void generated_requests_are_bounded(void)
{
	uint64_t seed = (uint64_t)env_double("RASTERD_GEN_SEED", GEN_DEFAULT_SEED);
	double secs = env_double("RASTERD_GEN_SECONDS", GEN_DEFAULT_SECONDS);
	const char *only = getenv("RASTERD_GEN_REQUEST");

	printf("# seed %llu, %s (replay: RASTERD_GEN_SEED=%llu RASTERD_GEN_REQUEST=I)\n",
	       (unsigned long long)seed, only && *only ? "one request" : "for a time",
	       (unsigned long long)seed);
	if (only && *only)
		run_seed(seed, strtoull(only, NULL, 10), 1, INFINITY);
	else
		run_seed(seed, 0, UINT64_MAX, secs);
}

/*
 * The requests of other seeds that broke a bound once (tests/hostile/
 * README.md, "Holes it has found"), each replayed alone.
 */
static void holes_found_stay_closed(void)
{
	static const struct {
		uint64_t seed, index;
	} holes[] = {
		{2, 79}, /* a tall exact polygon: its scratch given back between its bands */
		{5, 73}, /* images through a stencil on a 216 x 16,384 layer: its scratch cleared whole */
	};

	for (size_t i = 0; i < sizeof(holes) / sizeof(holes[0]); i++) {
		printf("# seed %llu request %llu\n", (unsigned long long)holes[i].seed,
		       (unsigned long long)holes[i].index);
		run_seed(holes[i].seed, holes[i].index, 1, INFINITY);
	}
}

/* fuzz_conn inputs: HELLO, then request i of seed for its small output. */
static int write_corpus(const char *dir, uint64_t seed, uint64_t count)
{
	struct proto_hello hello = {PROTO_VERSION};
	struct gen_request r = {0};
	uint8_t head[16];
	size_t head_len =
		proto_encode(head, sizeof(head), PROTO_HELLO, 0, &hello, sizeof(hello), NULL, 0);

	for (uint64_t i = 0; i < count; i++) {
		char path[4096];
		FILE *f;

		if (gen_request(&r, seed, i, FUZZ_W, FUZZ_H) < 0)
			return 1;
		snprintf(path, sizeof(path), "%s/gen-%llu-%llu", dir, (unsigned long long)seed,
			 (unsigned long long)i);
		f = fopen(path, "wb");
		if (!f || fwrite(head, 1, head_len, f) != head_len ||
		    fwrite(r.bytes, 1, r.len, f) != r.len || fclose(f) != 0) {
			fprintf(stderr, "%s: %s\n", path, strerror(errno));
			return 1;
		}
		printf("%s: %s\n", path, r.what);
	}
	gen_request_finish(&r);
	return 0;
}

int main(int argc, char **argv)
{
	const char *const extra[] = {NULL};
	const char *w = getenv("RASTERD_WRAPPER");

	if (argc == 5 && strcmp(argv[1], "--corpus") == 0)
		return write_corpus(argv[2], strtoull(argv[3], NULL, 10),
				    strtoull(argv[4], NULL, 10));
	if (w && *w) {
		printf("ok - generated_requests_are_bounded # skipped: under a wrapper (valgrind) "
		       "every draw is 20-50 times slower\n");
		return 0;
	}
	signal(SIGPIPE, SIG_IGN);
	if (daemon_start(&d, "800x480", extra) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(generated_requests_are_bounded);
	if (!getenv("RASTERD_GEN_REQUEST"))
		RUN(holes_found_stay_closed);
	CHECK(daemon_stop(&d) == 0, "daemon exits cleanly");
	return check_done();
}
