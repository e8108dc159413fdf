/* SPDX-License-Identifier: MIT */
/* The event loop, accepting clients, composing and presenting frames. */
#include <errno.h>
#include <malloc.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

#include "clock.h"
#include "conn.h"
#include "frame.h"
#include "log.h"
#include "server.h"
#include "session.h"

#define MAX_EVENTS 32

static int watch(struct server *s, int fd, uint32_t events, void *ptr)
{
	struct epoll_event ev = {.events = events, .data.ptr = ptr};

	if (epoll_ctl(s->epoll_fd, EPOLL_CTL_ADD, fd, &ev) < 0)
		return -errno;
	return 0;
}

void server_send_presented(struct client *const *clients, uint32_t n, uint64_t output_frame,
			   uint64_t time_ns)
{
	for (uint32_t i = 0; i < n; i++) {
		struct proto_presented p = {frame_take_presented(&clients[i]->frames), 0,
					    output_frame, time_ns};

		if (p.frame)
			conn_send(clients[i]->conn, PROTO_PRESENTED, 0, &p, sizeof(p), NULL, 0);
	}
}

static void on_presented(void *data, uint64_t output_frame, uint64_t time_ns)
{
	struct server *s = data;

	s->flip_pending = false;
	server_send_presented(s->clients, s->nclients, output_frame, time_ns);
	if (s->panel)
		panel_presented(s->panel, clock_now_ns());
}

static void on_input(void *data, const struct proto_input *in)
{
	struct server *s = data;

	for (uint32_t i = 0; i < s->nclients; i++)
		request_panel_input(s->clients[i], in);
}

static void on_power(void *data, const struct proto_power *p)
{
	struct server *s = data;

	for (uint32_t i = 0; i < s->nclients; i++)
		request_panel_power(s->clients[i], p);
}

static void on_redraw(void *data)
{
	struct server *s = data;

	s->redraw = true;
}

static void sleep_ns(uint64_t ns)
{
	struct timespec ts = {(time_t)(ns / 1000000000u), (long)(ns % 1000000000u)};

	while (nanosleep(&ts, &ts) < 0 && errno == EINTR)
		;
}

/* The panel's lines and backlight, and its timer and buttons in the epoll set. */
static int open_panel(struct server *s, const struct server_config *cfg)
{
	static const struct panel_config none = {0};
	struct panel_env env = {cfg->gpio, sleep_ns, {on_input, on_power, on_redraw, s}};
	int ret;

	s->panel = panel_create(cfg->panel ? cfg->panel : &none, &env);
	if (!s->panel)
		return -ENODEV;
	s->env.panel = s->panel;
	s->timer_fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
	if (s->timer_fd < 0)
		return -errno;
	ret = watch(s, s->timer_fd, EPOLLIN, &s->timer_fd);
	for (unsigned i = 0; ret == 0 && i < panel_nbuttons(s->panel); i++) {
		s->button_fd[i] = panel_button_fd(s->panel, i);
		ret = watch(s, s->button_fd[i], EPOLLIN, &s->button_fd[i]);
	}
	return ret;
}

void server_signal_mask(sigset_t *mask)
{
	sigemptyset(mask);
	sigaddset(mask, SIGTERM);
	sigaddset(mask, SIGINT);
}

static int open_signals(struct server *s)
{
	sigset_t mask;

	server_signal_mask(&mask);
	if (sigprocmask(SIG_BLOCK, &mask, NULL) < 0)
		return -errno;
	/* no configuration to reload: these must not end the daemon */
	signal(SIGPIPE, SIG_IGN);
	signal(SIGHUP, SIG_IGN);
	signal(SIGUSR1, SIG_IGN);
	signal(SIGUSR2, SIG_IGN);
	s->signal_fd = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
	if (s->signal_fd < 0)
		return -errno;
	return watch(s, s->signal_fd, EPOLLIN, &s->signal_fd);
}

static int open_backend(struct server *s, const char *spec)
{
	struct backend_listener l = {on_presented, s};
	s->impl = backend_find(spec);
	if (!s->impl) {
		log_error("unknown or not built backend '%s'", spec);
		return -ENODEV;
	}
	s->backend = panel_open_display(s->panel, s->impl, backend_args(spec), &l);
	if (!s->backend)
		return -ENODEV;
	s->impl->describe(s->backend, &s->desc);
	s->backend_fd = s->impl->fd(s->backend);
	if (s->backend_fd >= 0)
		return watch(s, s->backend_fd, EPOLLIN, &s->backend_fd);
	return 0;
}

int server_init(struct server *s, const struct server_config *cfg)
{
	int ret;

	memset(s, 0, sizeof(*s));
	s->signal_fd = s->backend_fd = s->timer_fd = -1;
	s->timer_at = UINT64_MAX;
	s->listen_fd = cfg->listen_fd;
	s->max_clients = cfg->max_clients;
	s->max_per_uid = cfg->max_clients_per_uid;
	s->hello_timeout_ns = (uint64_t)cfg->hello_timeout_ms * 1000000u;
	s->access = cfg->access;
	s->epoll_fd = epoll_create1(EPOLL_CLOEXEC);
	s->clients = calloc(cfg->max_clients, sizeof(*s->clients));
	s->layers = calloc(cfg->max_clients, sizeof(*s->layers));
	s->raster = raster_ctx_create();
	s->env = (struct request_env){
		s->raster,    &s->comp,	      &s->desc,
		&s->next_seq, s->max_clients, (uint64_t)cfg->max_draw_ms * 1000000u,
		NULL,	      NULL,
		cfg->version, cfg->backend, s->backends, &s->stripes};
	backend_names(s->backends, sizeof(s->backends));
	if (cfg->threads > 1)
		s->workers = workers_create(cfg->threads);
	if (s->epoll_fd < 0 || !s->clients || !s->layers || !s->raster ||
	    (cfg->threads > 1 && !s->workers) || stripes_init(&s->stripes, s->workers, s->raster) < 0)
		return -ENOMEM;
	s->env.stripes = &s->stripes;
	ret = request_text_start(&s->env, cfg->glyph_cache);
	if (ret == 0)
		ret = open_signals(s);
	if (ret == 0)
		ret = watch(s, s->listen_fd, EPOLLIN, &s->listen_fd);
	if (ret == 0)
		ret = open_panel(s, cfg);
	if (ret == 0)
		ret = open_backend(s, cfg->backend);
	if (ret == 0)
		ret = compositor_init(&s->comp, s->desc.width, s->desc.height);
	s->comp.workers = s->workers;
	if (ret < 0 && ret != -ENODEV) /* the backend has said why it failed */
		log_error("cannot start: %s", strerror(-ret));
	return ret;
}

void server_finish(struct server *s)
{
	for (uint32_t i = 0; i < s->nclients; i++)
		session_destroy(s->clients[i]);
	free(s->clients);
	free(s->layers);
	/* the backlight goes off before the display */
	panel_destroy(s->panel);
	if (s->impl)
		s->impl->destroy(s->backend);
	if (s->timer_fd >= 0)
		close(s->timer_fd);
	compositor_finish(&s->comp);
	request_text_stop(&s->env);
	workers_destroy(s->workers);
	stripes_finish(&s->stripes);
	raster_ctx_destroy(s->raster);
	if (s->signal_fd >= 0)
		close(s->signal_fd);
	if (s->listen_fd >= 0)
		close(s->listen_fd);
	if (s->epoll_fd >= 0)
		close(s->epoll_fd);
}

static uint32_t clients_of(const struct server *s, uid_t uid)
{
	uint32_t n = 0;

	for (uint32_t i = 0; i < s->nclients; i++)
		n += s->clients[i]->conn->uid == uid;
	return n;
}

static void accept_client(struct server *s)
{
	int fd = accept4(s->listen_fd, NULL, NULL, SOCK_NONBLOCK | SOCK_CLOEXEC);
	struct client *c;
	uid_t uid;

	if (fd < 0)
		return;
	if (!access_check(s->access, fd, &uid)) {
		log_warn("refusing uid %d: not allowed", (int)uid);
		conn_refuse(fd, PROTO_ERR_STATE, "not allowed to use this display");
		return;
	}
	if (s->nclients == s->max_clients) {
		log_warn("refusing a client: already %u", s->max_clients);
		conn_refuse(fd, PROTO_ERR_LIMIT, "too many clients");
		return;
	}
	if (clients_of(s, uid) >= s->max_per_uid) {
		log_warn("refusing uid %d: already %u of its clients", (int)uid, s->max_per_uid);
		conn_refuse(fd, PROTO_ERR_LIMIT, "too many clients for this user");
		return;
	}
	c = session_create(fd);
	if (!c)
		return;
	c->hello_deadline_ns = clock_now_ns() + s->hello_timeout_ns;
	c->conn->events = EPOLLIN;
	if (watch(s, fd, c->conn->events, c) < 0) {
		session_destroy(c);
		return;
	}
	s->clients[s->nclients++] = c;
}

static void read_signal(struct server *s)
{
	struct signalfd_siginfo si;

	if (read(s->signal_fd, &si, sizeof(si)) == (ssize_t)sizeof(si)) {
		log_info("signal %u: exiting", si.ssi_signo);
		s->running = false;
	}
}

static void conn_event(struct conn *c, uint32_t events)
{
	if (events & EPOLLIN)
		conn_read(c);
	if (events & EPOLLOUT)
		conn_flush(c);
	if (events & (EPOLLHUP | EPOLLERR))
		c->dead = true;
}

static bool is_button(const struct server *s, const void *ptr)
{
	for (unsigned i = 0; i < PANEL_MAX_BUTTONS; i++) {
		if (ptr == &s->button_fd[i])
			return true;
	}
	return false;
}

static void panel_timer(struct server *s)
{
	uint64_t expirations;

	if (read(s->timer_fd, &expirations, sizeof(expirations)) < 0 && errno != EAGAIN)
		log_warn("panel timer: %s", strerror(errno));
	s->timer_at = UINT64_MAX;
	panel_tick(s->panel, clock_now_ns());
}

/* Arm the timer for the panel's next deadline (debounce, idle timeout), when it moved. */
static void arm_panel_timer(struct server *s)
{
	uint64_t at = panel_deadline(s->panel);
	struct itimerspec t = {0};

	if (at == s->timer_at)
		return;
	if (at != UINT64_MAX) {
		at = at ? at : 1; /* 0 would disarm it */
		t.it_value =
			(struct timespec){(time_t)(at / 1000000000u), (long)(at % 1000000000u)};
	}
	if (timerfd_settime(s->timer_fd, TFD_TIMER_ABSTIME, &t, NULL) < 0)
		log_warn("panel timer: %s", strerror(errno));
	s->timer_at = at;
}

static void handle_event(struct server *s, const struct epoll_event *ev)
{
	struct client *c = ev->data.ptr;

	if (ev->data.ptr == &s->listen_fd) {
		accept_client(s);
	} else if (ev->data.ptr == &s->signal_fd) {
		read_signal(s);
	} else if (ev->data.ptr == &s->backend_fd) {
		if (s->impl->dispatch(s->backend) < 0)
			log_warn("backend event handling failed");
	} else if (ev->data.ptr == &s->timer_fd) {
		panel_timer(s);
	} else if (is_button(s, ev->data.ptr)) {
		panel_button_ready(s->panel, (unsigned)((int *)ev->data.ptr - s->button_fd),
				   clock_now_ns());
	} else {
		conn_event(c->conn, ev->events);
	}
}

static bool handshake_pending(const struct client *c)
{
	return !c->hello_done && c->hello_deadline_ns && !c->conn->dead;
}

/* How long the loop may wait for the next handshake deadline: ms, 0 if past, -1 if none. */
static int handshake_wait_ms(const struct server *s)
{
	uint64_t now = clock_now_ns(), next = UINT64_MAX;

	for (uint32_t i = 0; i < s->nclients; i++) {
		const struct client *c = s->clients[i];

		if (handshake_pending(c) && c->hello_deadline_ns < next)
			next = c->hello_deadline_ns;
	}
	if (next == UINT64_MAX)
		return -1;
	/* Rounded up, so that the wait does not end just before the deadline. */
	return next <= now ? 0 : (int)((next - now + 999999) / 1000000);
}

/* Close the connections that have not completed HELLO by their deadline, telling them why. */
static void expire_handshakes(struct server *s)
{
	uint64_t now = clock_now_ns();

	for (uint32_t i = 0; i < s->nclients; i++) {
		struct conn *conn = s->clients[i]->conn;

		if (!handshake_pending(s->clients[i]) || s->clients[i]->hello_deadline_ns > now)
			continue;
		conn_send_error(conn, 0, PROTO_ERR_STATE, "no HELLO within the handshake timeout");
		conn_flush(conn);
		conn->dead = true;
	}
}

static bool frame_waiting(const struct compositor *comp, struct client *const *clients, uint32_t n)
{
	for (uint32_t i = 0; i < n; i++) {
		if (frame_is_queued(&clients[i]->frames))
			return true;
	}
	return !damage_empty(&comp->damage);
}

bool server_compose(struct compositor *comp, struct client *const *clients, uint32_t n,
		    const struct layer **layers)
{
	size_t nlayers = 0;

	if (!frame_waiting(comp, clients, n))
		return false;
	for (uint32_t i = 0; i < n; i++) {
		if (clients[i]->hello_done && !clients[i]->conn->dead)
			layers[nlayers++] = &clients[i]->layer;
	}
	compositor_compose(comp, layers, nlayers);
	for (uint32_t i = 0; i < n; i++)
		frame_compose(&clients[i]->frames);
	return true;
}

/* The backend did not take the composed frame: the clients' frames in it wait again. */
static void frames_back(struct server *s)
{
	for (uint32_t i = 0; i < s->nclients; i++)
		frame_back(&s->clients[i]->frames);
}

/* Compose and present when a frame waits and the display is free; true when one was shown. */
static bool present_frame(struct server *s)
{
	const struct damage *d = &s->comp.damage;
	int ret;

	if (s->redraw && !s->flip_pending) {
		struct damage all = {0};

		damage_add(&all,
			   raster_rect_of_size((int32_t)s->desc.width, (int32_t)s->desc.height));
		compositor_damage(&s->comp, &all);
		s->redraw = false;
	}
	if (s->flip_pending || !server_compose(&s->comp, s->clients, s->nclients, s->layers))
		return false;
	s->flip_pending = true;
	ret = s->impl->present(s->backend, s->comp.frame, s->comp.frame_stride, d);
	if (ret == -EBUSY) {
		s->flip_pending = false;
		frames_back(s);
		return false;
	}
	/* The backend has taken this damage; what arrives during the flip is the next frame's. */
	compositor_damage_done(&s->comp);
	if (ret < 0) {
		/* The display failed this frame; do not hold the clients back for it. */
		log_error("presenting a frame failed: %s", strerror(-ret));
		on_presented(s, 0, clock_now_ns());
	}
	return !s->flip_pending;
}

/*
 * Destroy closed connections; their layers leave damage behind, and the
 * memory they held goes back to the system.
 */
static void reap(struct server *s)
{
	uint32_t kept = 0, gone_clients = 0;

	for (uint32_t i = 0; i < s->nclients; i++) {
		struct client *c = s->clients[i];
		struct damage gone = {0};

		if (!c->conn->dead) {
			s->clients[kept++] = c;
			continue;
		}
		if (c->hello_done && c->layer.cur.visible) {
			damage_add(&gone, layer_output_rect(&c->layer));
			compositor_damage(&s->comp, &gone);
		}
		session_destroy(c);
		gone_clients++;
	}
	s->nclients = kept;
	/* a band cut short by its client's going leaves its scratch */
	if (gone_clients) {
		request_scratch_release(&s->env);
		malloc_trim(0);
	}
}

static void update_interest(struct server *s, struct client *c)
{
	uint32_t want = session_wanted_events(c);
	struct epoll_event ev = {.events = want, .data.ptr = c};

	if (want == c->conn->events || c->conn->dead)
		return;
	if (epoll_ctl(s->epoll_fd, EPOLL_CTL_MOD, c->conn->fd, &ev) < 0)
		c->conn->dead = true;
	c->conn->events = want;
}

/* Let every connection work through its buffered requests; true when some have more. */
static bool process_all(struct server *s)
{
	bool more = false;

	for (uint32_t i = 0; i < s->nclients; i++) {
		if (!s->clients[i]->conn->dead)
			more |= session_process(s->clients[i], &s->env);
	}
	return more;
}

/* Send what is queued; a client done after EOF is closed. */
static void flush_all(struct server *s)
{
	for (uint32_t i = 0; i < s->nclients; i++) {
		struct client *c = s->clients[i];

		request_panel_flush(c);
		conn_flush(c->conn);
		if (session_done(c))
			c->conn->dead = true;
		update_interest(s, c);
	}
}

int server_run(struct server *s)
{
	struct epoll_event ev[MAX_EVENTS];
	bool busy = true; /* show the first, black frame at once */

	s->running = true;
	while (s->running) {
		int n = epoll_wait(s->epoll_fd, ev, MAX_EVENTS, busy ? 0 : handshake_wait_ms(s));

		if (n < 0 && errno != EINTR) {
			log_error("epoll_wait: %s", strerror(errno));
			return -errno;
		}
		for (int i = 0; i < n; i++)
			handle_event(s, &ev[i]);
		/* A stop request does not wait for another band of a long draw. */
		if (!s->running)
			break;
		expire_handshakes(s);
		busy = process_all(s);
		/* Closed layers leave their damage before the frame is composed. */
		reap(s);
		busy |= present_frame(s);
		flush_all(s);
		/* After PRESENTED went out, before a layer is destroyed or published again. */
		compositor_catch_up(&s->comp);
		reap(s);
		/* a redraw asked for by an unblank (a pending flip's end wakes the loop anyway) */
		busy |= s->redraw && !s->flip_pending;
		arm_panel_timer(s);
	}
	return 0;
}
