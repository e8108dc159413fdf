/* SPDX-License-Identifier: MIT */
/*
 * Integration test harness: start the real rasterd (RASTERD_BIN) on the mem
 * backend in a fresh temporary directory, talk to it through its socket
 * with raw protocol messages, and read its front page from the mem file.
 */
#ifndef HARNESS_H
#define HARNESS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "proto.h"
#include "raster.h"

/*
 * How long the tests wait for an answer, in ms: 20 s, or 120 s when the
 * daemon runs under $RASTERD_WRAPPER (valgrind: a large draw takes 20-50
 * times as long, more on a loaded machine). A wait, not a bound: what
 * the daemon must answer within is a CHECK_TIME of its own.
 */
#define HARNESS_TIMEOUT_MS harness_timeout_ms()
int harness_timeout_ms(void);

struct daemon {
	pid_t pid;
	char dir[64];
	char socket[128];
	char mem[128];
};

/*
 * Start rasterd with "--backend mem:ARGS" plus extra (NULL-terminated, may
 * be NULL) and wait until it accepts connections; 0 or -1. The daemon runs
 * under $RASTERD_WRAPPER when set (e.g. "valgrind --error-exitcode=9").
 */
int daemon_start(struct daemon *d, const char *mem_args, const char *const *extra);
/*
 * Send sig and wait up to 20 s: the exit status, or -1 when it was killed
 * by a signal or did not exit (then it is SIGKILLed).
 */
int daemon_signal_wait(struct daemon *d, int sig);
/* Remove the temporary directory and what the daemon left in it. */
void daemon_cleanup(struct daemon *d);
/* SIGTERM, wait and clean up: the exit status or -1. */
int daemon_stop(struct daemon *d);

/* A raw protocol connection; events are read into buf. */
struct client {
	int fd;
	uint32_t requests; /* requests sent so far */
	struct proto_welcome welcome;
	uint8_t buf[PROTO_MAX_MESSAGE];
	size_t len;
	uint8_t msg[PROTO_MAX_MESSAGE] __attribute__((aligned(4)));
};

/* Connect (no HELLO); NULL on failure. */
struct client *client_connect(const struct daemon *d);
/* Connect and complete HELLO / WELCOME; NULL on failure. */
struct client *client_open(const struct daemon *d);
void client_close(struct client *c);

/* Send one request; returns its request number, 0 on failure. */
uint32_t client_send(struct client *c, uint16_t opcode, uint16_t flags, const void *payload,
		     size_t len, const void *tail, size_t tail_len);
/*
 * Send one request (payload only, at most 4 KiB) with nfds descriptors
 * (SCM_RIGHTS, at most 16): its request number, 0 on failure.
 */
uint32_t client_send_fds(struct client *c, uint16_t opcode, const void *payload, size_t len,
			 const int *fds, int nfds);
/* Send raw bytes as they are; 0 or -1. */
int client_send_raw(struct client *c, const void *bytes, size_t len);

/* Next event within timeout_ms: 1 and *ev (pointing into c->msg), 0 on EOF, -1 on timeout or error.
 */
int client_next_event(struct client *c, struct proto_event *ev, int timeout_ms);
/* Skip events until one of opcode arrives: 1, or 0 / -1 like client_next_event. */
int client_wait(struct client *c, uint16_t opcode, struct proto_event *ev, int timeout_ms);

/* Convenience requests. */
uint32_t client_color(struct client *c, uint32_t argb);
uint32_t client_clear(struct client *c, uint32_t argb);
uint32_t client_rect(struct client *c, float x, float y, float w, float h);
uint32_t client_layer(struct client *c, int32_t x, int32_t y, uint32_t w, uint32_t h, int32_t z,
		      bool visible);
/* PRESENT and wait for its PRESENTED: the frame number, 0 on failure. */
uint32_t client_present_wait(struct client *c);
/* SYNC and wait for SYNC_DONE: 0 or -1. */
int client_sync(struct client *c);

/*
 * What the requests sent so far were answered: a SYNC is sent and the
 * events up to its SYNC_DONE read; the ERRORs among them counted, the
 * first one's request, code and text (NUL-ended) kept.
 */
struct answer {
	int errors;
	uint32_t request, code;
	char text[PROTO_MAX_ERROR_TEXT + 1];
	bool synced; /* SYNC_DONE came */
};
struct answer client_answer(struct client *c);

/* Whether text names name (an opcode's, say), in any case. */
bool text_names(const char *text, const char *name);

/* The front page of the mem file. */
struct front {
	uint32_t width, height, format;
	uint64_t frame;
	uint32_t *xrgb; /* width * height, expanded to 0x00RRGGBB; malloc'd */
};

/*
 * Consistent copy of the front page, expanded to XRGB8888 with this
 * harness's own formulas (v5 -> v5 * 255 / 31 rounded, and so on).
 * 0 or -1. Free with front_free().
 */
int front_read(const struct daemon *d, struct front *f);
void front_free(struct front *f);

/* Whether the front page's first n pixels are all xrgb (0x00RRGGBB). */
bool front_all(const struct daemon *d, uint32_t xrgb, size_t n);

/*
 * For test programs (after check.h): CHECK that the next ERROR of c, within
 * HARNESS_TIMEOUT_MS, refuses request n with code err, and that after a PRESENT
 * the front page's first npix pixels are still all xrgb, so nothing was
 * drawn; what names the case in the failures. A macro, so that the CHECKs
 * count for, and report the line of, the test that calls it.
 */
#define CHECK_REFUSED_CLEAN(c, d, n, err, xrgb, npix, what)                                        \
	do {                                                                                       \
		struct proto_event refused_ev_;                                                    \
		CHECK(client_wait((c), PROTO_ERROR, &refused_ev_, HARNESS_TIMEOUT_MS) == 1 &&      \
			      refused_ev_.u.error.e.request == (n) &&                              \
			      refused_ev_.u.error.e.code == (err),                                 \
		      "%s: no error %u for request %u", (what), (err), (n));                       \
		CHECK(client_present_wait(c) && front_all((d), (xrgb), (npix)),                    \
		      "%s: something was drawn", (what));                                          \
	} while (0)

/* The mem header's blanked flag (BLANK), -1 when it cannot be read. */
long daemon_blanked(const struct daemon *d);

/*
 * Run RASTERD_BIN (never under $RASTERD_WRAPPER) with args (NULL-terminated,
 * at most 30) and env (putenv text, may be NULL) until it exits: its exit
 * status (-1 when killed by a signal), what it wrote to stdout and stderr
 * in out (NUL-terminated, cut at cap).
 */
int rasterd_run(const char *const *args, const char *env, char *out, size_t cap);

/* Largest per-channel difference of two 0x00RRGGBB pixels. */
int pixel_diff(uint32_t a, uint32_t b);

/*
 * The stripes the daemon draws a request in when it draws it at once
 * (band.h: a costly draw is cut at a row that depends on the request
 * alone): the message of opcode, flags, payload and tail drawn with st
 * into s, by the daemon's cost model. Their clips in out; 1 or 2 of them,
 * 0 when the request does not decode or is drawn in bands. So a test
 * draws its reference in the same stripes, one rasterizer call each.
 */
int harness_stripes(uint16_t opcode, uint16_t flags, const void *payload, size_t len,
		    const void *tail, size_t tail_len, const struct raster_style *st,
		    const struct raster_surface *s, struct raster_rect out[2]);

#endif
