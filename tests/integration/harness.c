/* SPDX-License-Identifier: MIT */
/* Integration test harness: a real daemon, raw sockets, the mem file. */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "backends/mem_format.h"
#include "band.h"
#include "harness.h"

static int connect_to(const char *path)
{
	struct sockaddr_un addr = {.sun_family = AF_UNIX};
	int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);

	snprintf(addr.sun_path, sizeof(addr.sun_path), "%s", path);
	if (fd >= 0 && connect(fd, (struct sockaddr *)&addr, sizeof(addr)) == 0)
		return fd;
	if (fd >= 0)
		close(fd);
	return -1;
}

static void exec_daemon(const struct daemon *d, const char *mem_args, const char *const *extra)
{
	char backend[256], wrapper[256];
	const char *argv[48];
	int n = 0;
	const char *w = getenv("RASTERD_WRAPPER");

	snprintf(backend, sizeof(backend), "mem%s%s", mem_args && *mem_args ? ":" : "",
		 mem_args ? mem_args : "");
	snprintf(wrapper, sizeof(wrapper), "%s", w ? w : "");
	for (char *save = NULL, *t = strtok_r(wrapper, " ", &save); t && n < 16;
	     t = strtok_r(NULL, " ", &save))
		argv[n++] = t;
	argv[n++] = RASTERD_BIN;
	argv[n++] = "--backend";
	argv[n++] = backend;
	argv[n++] = "--mem-file";
	argv[n++] = d->mem;
	argv[n++] = "--socket";
	argv[n++] = d->socket;
	argv[n++] = "--log-level";
	argv[n++] = "error";
	/* under valgrind a draw takes 20-50 times its CPU time: the ceiling is for native runs */
	if (w && *w) {
		argv[n++] = "--max-draw-ms";
		argv[n++] = "600000";
	}
	for (int i = 0; extra && extra[i] && n < 47; i++)
		argv[n++] = extra[i];
	argv[n] = NULL;
	execvp(argv[0], (char *const *)argv);
	_exit(127);
}

int harness_timeout_ms(void)
{
	const char *w = getenv("RASTERD_WRAPPER");

	return w && *w ? 120000 : 20000;
}

int daemon_start(struct daemon *d, const char *mem_args, const char *const *extra)
{
	snprintf(d->dir, sizeof(d->dir), "/tmp/rasterd-test-XXXXXX");
	if (!mkdtemp(d->dir))
		return -1;
	snprintf(d->socket, sizeof(d->socket), "%s/sock", d->dir);
	snprintf(d->mem, sizeof(d->mem), "%s/fb", d->dir);
	d->pid = fork();
	if (d->pid < 0)
		return -1;
	if (d->pid == 0)
		exec_daemon(d, mem_args, extra);
	for (int i = 0; i < 2000; i++) {
		int fd = connect_to(d->socket);

		if (fd >= 0) {
			close(fd);
			return 0;
		}
		if (waitpid(d->pid, NULL, WNOHANG) == d->pid)
			return -1;
		usleep(10000);
	}
	return -1;
}

int daemon_signal_wait(struct daemon *d, int sig)
{
	int status = 0;

	kill(d->pid, sig);
	for (int i = 0; i < 2000; i++) {
		if (waitpid(d->pid, &status, WNOHANG) == d->pid)
			return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
		usleep(10000);
	}
	kill(d->pid, SIGKILL);
	waitpid(d->pid, NULL, 0);
	return -1;
}

void daemon_cleanup(struct daemon *d)
{
	unlink(d->socket);
	unlink(d->mem);
	rmdir(d->dir);
}

int daemon_stop(struct daemon *d)
{
	int ret = daemon_signal_wait(d, SIGTERM);

	daemon_cleanup(d);
	return ret;
}

struct client *client_connect(const struct daemon *d)
{
	struct client *c = calloc(1, sizeof(*c));

	if (!c)
		return NULL;
	c->fd = connect_to(d->socket);
	if (c->fd < 0) {
		free(c);
		return NULL;
	}
	return c;
}

struct client *client_open(const struct daemon *d)
{
	struct client *c = client_connect(d);
	struct proto_hello h = {PROTO_VERSION};
	struct proto_event ev;

	if (!c)
		return NULL;
	if (!client_send(c, PROTO_HELLO, 0, &h, sizeof(h), NULL, 0) ||
	    client_next_event(c, &ev, HARNESS_TIMEOUT_MS) != 1 || ev.opcode != PROTO_WELCOME) {
		client_close(c);
		return NULL;
	}
	c->welcome = ev.u.welcome;
	return c;
}

void client_close(struct client *c)
{
	if (!c)
		return;
	close(c->fd);
	free(c);
}

int client_send_raw(struct client *c, const void *bytes, size_t len)
{
	const uint8_t *p = bytes;

	while (len) {
		ssize_t n = send(c->fd, p, len, MSG_NOSIGNAL);

		if (n < 0 && errno == EINTR)
			continue;
		if (n <= 0)
			return -1;
		p += n;
		len -= (size_t)n;
	}
	return 0;
}

uint32_t client_send(struct client *c, uint16_t opcode, uint16_t flags, const void *payload,
		     size_t len, const void *tail, size_t tail_len)
{
	static uint8_t out[PROTO_MAX_MESSAGE];
	size_t n = proto_encode(out, sizeof(out), opcode, flags, payload, len, tail, tail_len);

	if (!n || client_send_raw(c, out, n) < 0)
		return 0;
	return ++c->requests;
}

uint32_t client_send_fds(struct client *c, uint16_t opcode, const void *payload, size_t len,
			 const int *fds, int nfds)
{
	union {
		struct cmsghdr h;
		char buf[CMSG_SPACE(16 * sizeof(int))];
	} ctl;
	static uint8_t msg[4096];
	size_t n = proto_encode(msg, sizeof(msg), opcode, 0, payload, len, NULL, 0);
	struct iovec iov = {msg, n};
	struct msghdr m = {.msg_iov = &iov, .msg_iovlen = 1};

	memset(&ctl, 0, sizeof(ctl));
	if (nfds) {
		struct cmsghdr *h;

		m.msg_control = ctl.buf;
		m.msg_controllen = CMSG_SPACE((size_t)nfds * sizeof(int));
		h = CMSG_FIRSTHDR(&m);
		h->cmsg_level = SOL_SOCKET;
		h->cmsg_type = SCM_RIGHTS;
		h->cmsg_len = CMSG_LEN((size_t)nfds * sizeof(int));
		memcpy(CMSG_DATA(h), fds, (size_t)nfds * sizeof(int));
	}
	if (!n || sendmsg(c->fd, &m, MSG_NOSIGNAL) != (ssize_t)n)
		return 0;
	return ++c->requests;
}

/* Move one whole message from buf to msg: true when there was one. */
static bool take_message(struct client *c, struct proto_event *ev, int *ret)
{
	struct proto_header h;

	if (c->len < sizeof(h))
		return false;
	memcpy(&h, c->buf, sizeof(h));
	if (h.size < sizeof(h) || h.size > PROTO_MAX_MESSAGE) {
		*ret = -1;
		return true;
	}
	if (c->len < h.size)
		return false;
	memcpy(c->msg, c->buf, h.size);
	memmove(c->buf, c->buf + h.size, c->len - h.size);
	c->len -= h.size;
	*ret = proto_decode_event(c->msg, h.size, ev) == 0 ? 1 : -1;
	return true;
}

int client_next_event(struct client *c, struct proto_event *ev, int timeout_ms)
{
	int ret;

	while (!take_message(c, ev, &ret)) {
		struct pollfd p = {c->fd, POLLIN, 0};
		ssize_t n;

		if (poll(&p, 1, timeout_ms) != 1)
			return -1;
		n = recv(c->fd, c->buf + c->len, sizeof(c->buf) - c->len, 0);
		if (n == 0)
			return 0;
		if (n < 0)
			return errno == ECONNRESET ? 0 : -1;
		c->len += (size_t)n;
	}
	return ret;
}

int client_wait(struct client *c, uint16_t opcode, struct proto_event *ev, int timeout_ms)
{
	int ret;

	while ((ret = client_next_event(c, ev, timeout_ms)) == 1) {
		if (ev->opcode == opcode)
			return 1;
	}
	return ret;
}

uint32_t client_color(struct client *c, uint32_t argb)
{
	struct proto_set_color p = {argb};

	return client_send(c, PROTO_SET_COLOR, 0, &p, sizeof(p), NULL, 0);
}

uint32_t client_clear(struct client *c, uint32_t argb)
{
	struct proto_clear p = {argb};

	return client_send(c, PROTO_CLEAR, 0, &p, sizeof(p), NULL, 0);
}

uint32_t client_rect(struct client *c, float x, float y, float w, float h)
{
	struct proto_rect p = {x, y, w, h};

	return client_send(c, PROTO_RECT, 0, &p, sizeof(p), NULL, 0);
}

uint32_t client_layer(struct client *c, int32_t x, int32_t y, uint32_t w, uint32_t h, int32_t z,
		      bool visible)
{
	struct proto_set_layer p = {x, y, w, h, z, visible};

	return client_send(c, PROTO_SET_LAYER, 0, &p, sizeof(p), NULL, 0);
}

uint32_t client_present_wait(struct client *c)
{
	struct proto_event ev;

	if (!client_send(c, PROTO_PRESENT, 0, NULL, 0, NULL, 0))
		return 0;
	if (client_wait(c, PROTO_PRESENTED, &ev, HARNESS_TIMEOUT_MS) != 1)
		return 0;
	return ev.u.presented.frame;
}

int client_sync(struct client *c)
{
	struct proto_sync s = {0x5eed};
	struct proto_event ev;

	if (!client_send(c, PROTO_SYNC, 0, &s, sizeof(s), NULL, 0))
		return -1;
	if (client_wait(c, PROTO_SYNC_DONE, &ev, HARNESS_TIMEOUT_MS) != 1)
		return -1;
	return ev.u.sync_done.token == s.token ? 0 : -1;
}

struct answer client_answer(struct client *c)
{
	struct proto_sync s = {0xa25e};
	struct answer a = {0};
	struct proto_event ev;

	if (!client_send(c, PROTO_SYNC, 0, &s, sizeof(s), NULL, 0))
		return a;
	while (client_next_event(c, &ev, HARNESS_TIMEOUT_MS) == 1) {
		if (ev.opcode == PROTO_SYNC_DONE && ev.u.sync_done.token == s.token) {
			a.synced = true;
			break;
		}
		if (ev.opcode == PROTO_ERROR && a.errors++ == 0) {
			a.request = ev.u.error.e.request;
			a.code = ev.u.error.e.code;
			snprintf(a.text, sizeof(a.text), "%.*s", (int)ev.u.error.e.len,
				 ev.u.error.text);
		}
	}
	return a;
}

bool text_names(const char *text, const char *name)
{
	size_t n = strlen(name);

	for (; *text; text++)
		if (strncasecmp(text, name, n) == 0)
			return true;
	return n == 0;
}

static uint32_t expand(uint32_t v, uint32_t max)
{
	return (v * 255 + max / 2) / max;
}

/* One pixel of a page in format, to 0x00RRGGBB. */
static uint32_t to_xrgb(const uint8_t *row, uint32_t x, uint32_t format)
{
	uint32_t p32;
	uint16_t p16;

	switch (format) {
	case PROTO_FORMAT_RGB565:
	case PROTO_FORMAT_BGR565: {
		memcpy(&p16, row + 2 * x, 2);
		uint32_t hi = expand(p16 >> 11, 31), mid = expand(p16 >> 5 & 63, 63);
		uint32_t lo = expand(p16 & 31, 31);
		return format == PROTO_FORMAT_RGB565 ? hi << 16 | mid << 8 | lo
						     : lo << 16 | mid << 8 | hi;
	}
	case PROTO_FORMAT_RGB888:
		return (uint32_t)row[3 * x + 2] << 16 | (uint32_t)row[3 * x + 1] << 8 | row[3 * x];
	case PROTO_FORMAT_XBGR8888:
		memcpy(&p32, row + 4 * x, 4);
		return (p32 & 0xff) << 16 | (p32 & 0xff00) | (p32 >> 16 & 0xff);
	default:
		memcpy(&p32, row + 4 * x, 4);
		return p32 & 0xffffff;
	}
}

static int copy_front(const struct mem_header *h, const uint8_t *base, struct front *f)
{
	uint64_t frame;

	do {
		frame = __atomic_load_n(&h->frame, __ATOMIC_ACQUIRE);
		uint32_t i = __atomic_load_n(&h->front, __ATOMIC_ACQUIRE);
		const uint8_t *page = base + h->header_size + (size_t)i * h->page_size;

		for (uint32_t y = 0; y < f->height; y++) {
			for (uint32_t x = 0; x < f->width; x++)
				f->xrgb[y * f->width + x] =
					to_xrgb(page + (size_t)y * h->stride, x, f->format);
		}
		__atomic_thread_fence(__ATOMIC_ACQUIRE);
	} while (__atomic_load_n(&h->frame, __ATOMIC_RELAXED) != frame);
	f->frame = frame;
	return 0;
}

int front_read(const struct daemon *d, struct front *f)
{
	int fd = open(d->mem, O_RDONLY | O_CLOEXEC);
	struct stat st;
	void *map;
	int ret = -1;

	memset(f, 0, sizeof(*f));
	if (fd < 0)
		return -1;
	if (fstat(fd, &st) == 0 && (size_t)st.st_size >= sizeof(struct mem_header)) {
		map = mmap(NULL, (size_t)st.st_size, PROT_READ, MAP_SHARED, fd, 0);
		if (map != MAP_FAILED) {
			const struct mem_header *h = map;

			f->width = h->width;
			f->height = h->height;
			f->format = h->format;
			f->xrgb = malloc((size_t)h->width * h->height * 4);
			if (h->magic == MEM_MAGIC && h->version == MEM_VERSION && f->xrgb &&
			    h->header_size + (uint64_t)MEM_PAGES * h->page_size <=
				    (uint64_t)st.st_size)
				ret = copy_front(h, map, f);
			munmap(map, (size_t)st.st_size);
		}
	}
	close(fd);
	return ret;
}

void front_free(struct front *f)
{
	free(f->xrgb);
	f->xrgb = NULL;
}

bool front_all(const struct daemon *d, uint32_t xrgb, size_t n)
{
	struct front f = {0};
	bool all = front_read(d, &f) == 0 && (size_t)f.width * f.height >= n;

	for (size_t i = 0; all && i < n; i++)
		all = f.xrgb[i] == xrgb;
	front_free(&f);
	return all;
}

int pixel_diff(uint32_t a, uint32_t b)
{
	int m = 0;

	for (int s = 0; s < 24; s += 8) {
		int d = abs((int)(a >> s & 0xff) - (int)(b >> s & 0xff));

		if (d > m)
			m = d;
	}
	return m;
}

long daemon_blanked(const struct daemon *d)
{
	struct mem_header h;
	int fd = open(d->mem, O_RDONLY | O_CLOEXEC);
	ssize_t n = fd >= 0 ? pread(fd, &h, sizeof(h), 0) : -1;

	if (fd >= 0)
		close(fd);
	return n == (ssize_t)sizeof(h) ? (long)h.blanked : -1;
}

int rasterd_run(const char *const *args, const char *env, char *out, size_t cap)
{
	const char *argv[32] = {RASTERD_BIN};
	int pipefd[2], status = -1;
	size_t len = 0;
	ssize_t n;
	pid_t pid;

	for (int i = 0; args[i] && i < 30; i++)
		argv[i + 1] = args[i];
	if (pipe(pipefd) < 0)
		return -1;
	pid = fork();
	if (pid == 0) {
		dup2(pipefd[1], 1);
		dup2(pipefd[1], 2);
		close(pipefd[0]);
		if (env)
			putenv((char *)env);
		execv(RASTERD_BIN, (char *const *)argv);
		_exit(127);
	}
	close(pipefd[1]);
	while (len + 1 < cap && (n = read(pipefd[0], out + len, cap - 1 - len)) > 0)
		len += (size_t)n;
	out[len] = '\0';
	close(pipefd[0]);
	waitpid(pid, &status, 0);
	return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int harness_stripes(uint16_t opcode, uint16_t flags, const void *payload, size_t len,
		    const void *tail, size_t tail_len, const struct raster_style *st,
		    const struct raster_surface *s, struct raster_rect out[2])
{
	static uint8_t msg[PROTO_MAX_MESSAGE] __attribute__((aligned(8)));
	static struct band b;
	struct raster_rect clip = raster_surface_box(s);
	struct proto_request req;
	const char *why = "";
	size_t n = proto_encode(msg, sizeof(msg), opcode, flags, payload, len, tail, tail_len);

	if (!n || proto_decode_request(msg, n, &req, &why) != PROTO_ERR_NONE ||
	    band_plan(&b, &req, st, NULL, s, SIZE_MAX, &why) < 0 || band_active(&b))
		return 0;
	out[0] = out[1] = clip;
	if (b.stripe <= clip.y0 || b.stripe >= clip.y1)
		return 1;
	out[0].y1 = out[1].y0 = b.stripe;
	return 2;
}
