/* SPDX-License-Identifier: MIT */
/*
 * The daemon's state and its event loop: one thread, one epoll set over the
 * listening socket, a signalfd, the backend's fd, the panel's button
 * lines and its timer (panel.h: debounce and idle timeout), and the
 * connections.
 *
 * Each loop turn: wait (not at all while a connection has buffered work,
 * else until the earliest handshake deadline or for ever), read and write
 * what is ready, close connections whose HELLO is overdue, let every
 * connection carry out a bounded batch of its buffered requests, compose
 * and present when a frame is waiting and the backend is free, then
 * destroy closed connections (also those done after EOF). A stop signal
 * ends the loop right after the waiting, before any more drawing.
 */
#ifndef SERVER_H
#define SERVER_H

#include <signal.h>
#include <stdbool.h>
#include <stdint.h>

#include "access.h"
#include "backend.h"
#include "compositor.h"
#include "gpio.h"
#include "panel.h"
#include "raster.h"
#include "request.h"
#include "stripes.h"
#include "workers.h"

struct client;

struct server_config {
	const char *backend; /* "name[:args]", outlives the server */
	const char *version; /* the daemon's version, SERVER_INFO's, outlives the server */
	int listen_fd;	     /* a listening socket, owned by the server */
	uint32_t max_clients;
	uint32_t max_clients_per_uid;	  /* clients of one uid at once */
	uint32_t hello_timeout_ms;	  /* from accept to HELLO carried out */
	uint32_t max_draw_ms;		  /* CPU time one request's bands may take */
	uint32_t glyph_cache;		  /* bytes of the text engine's glyph cache */
	uint32_t threads;		  /* drawing stripes and composing (workers.h), 1.. */
	const struct access_list *access; /* who may connect, outlives the server */
	const struct panel_config *panel; /* reset, backlight, buttons, idle timeout */
	const struct gpio_ops *gpio;	  /* NULL when built without GPIO support */
};

struct server {
	int epoll_fd, listen_fd, signal_fd, backend_fd;
	const struct backend_impl *impl;
	struct backend *backend;
	struct backend_desc desc;
	struct compositor comp;
	struct raster_ctx *raster;
	struct workers *workers;  /* NULL with one thread */
	struct stripes stripes;	  /* draws cut in stripes, raster their first context */
	struct client **clients;
	const struct layer **layers; /* scratch for the compositor */
	uint32_t nclients, max_clients, max_per_uid;
	uint64_t hello_timeout_ns;
	const struct access_list *access;
	uint32_t next_seq;	/* stacking order of new layers */
	struct request_env env; /* what requests reach of the above */
	char backends[PROTO_MAX_INFO_TEXT + 1]; /* backend_names(), for SERVER_INFO */
	struct panel *panel;
	int timer_fd;			  /* the panel's next deadline */
	uint64_t timer_at;		  /* what timer_fd is armed for, UINT64_MAX: not */
	int button_fd[PANEL_MAX_BUTTONS]; /* watched; the data of their epoll events */
	bool redraw;			  /* the panel wants a whole frame presented */
	bool flip_pending;		  /* presented but not yet on screen */
	bool running;
};

/* Set up everything but the listening socket (given): 0 or -errno, logged. */
int server_init(struct server *s, const struct server_config *cfg);
void server_finish(struct server *s);

/*
 * The signals that stop the server (SIGTERM, SIGINT). Blocking them before
 * anything else lets a stop request during start-up end in a clean exit.
 */
void server_signal_mask(sigset_t *mask);

/* Run until SIGTERM or SIGINT: 0, or -errno on a fatal error. */
int server_run(struct server *s);

/*
 * The steps of presenting that need no backend, so that they can be run
 * without one. Compose: when a frame waits (a client's published frame
 * or the compositor's damage), recompose from the layers of the live
 * clients[0, n) that said HELLO (layers: room for n) and move their
 * queued frames in flight; false when nothing waits. Send presented:
 * output_frame is on screen, PRESENTED to each client whose frame was in
 * it.
 */
bool server_compose(struct compositor *comp, struct client *const *clients, uint32_t n,
		    const struct layer **layers);
void server_send_presented(struct client *const *clients, uint32_t n, uint64_t output_frame,
			   uint64_t time_ns);

#endif
