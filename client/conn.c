// SPDX-License-Identifier: MIT
/*
 * A connection to the daemon: the socket, the handshake, and the send
 * buffer that batches requests so that drawing calls make no system call;
 * a request that passes a descriptor is written at once, the descriptor
 * with its first byte.
 */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <sys/un.h>
#include <unistd.h>

#include "client.h"

_Static_assert(sizeof(struct rd_point) == sizeof(struct proto_point), "point layout");
_Static_assert((int)RD_MAX_ERROR_TEXT == (int)PROTO_MAX_ERROR_TEXT, "error text limit");
_Static_assert((int)RD_FORMAT_BGR565 == (int)PROTO_FORMAT_BGR565, "formats");
_Static_assert((int)RD_REFUSED_NO_MEMORY == (int)PROTO_ERR_NO_MEMORY, "refusal codes");
_Static_assert((int)RD_CAPS_SNAPSHOT == (int)PROTO_CAPS_SNAPSHOT, "caps");

int conn_fail(struct rd_conn *c, int err)
{
	if (!c->fatal)
		c->fatal = err;
	return c->fatal;
}

void *conn_scratch(struct rd_conn *c, size_t n)
{
	uint8_t *p;

	if (n <= c->scratch_cap)
		return c->scratch;
	p = realloc(c->scratch, n);
	if (!p)
		return NULL;
	c->scratch = p;
	c->scratch_cap = n;
	return p;
}

/* Wait until the socket takes more bytes, reading events meanwhile. */
static int wait_writable(struct rd_conn *c)
{
	struct pollfd p = { .fd = c->fd, .events = POLLIN | POLLOUT };
	int ret;

	if (poll(&p, 1, -1) < 0)
		return errno == EINTR ? 0 : conn_fail(c, -errno);
	if (p.revents & (POLLIN | POLLHUP | POLLERR)) {
		ret = events_read(c);
		if (ret < 0)
			return ret;
	}
	return 0;
}

/*
 * The daemon closed the connection: what it said before (a refusal of the
 * whole connection, say) is still readable and may name the reason.
 */
static int hung_up(struct rd_conn *c)
{
	events_read(c);
	return conn_fail(c, -ECONNRESET);
}

/*
 * One write of the send buffer from byte done: with fd (when >= 0) passed
 * alongside as SCM_RIGHTS, else plain. A stream socket attaches the
 * descriptor to the first byte this write takes, or, when it takes none
 * (EAGAIN, EINTR), to no byte: it goes with the next attempt.
 */
static ssize_t send_from(struct rd_conn *c, size_t done, int fd)
{
	union {
		struct cmsghdr h;
		char buf[CMSG_SPACE(sizeof(int))];
	} ctl;
	struct iovec iov = {c->out + done, c->out_len - done};
	struct msghdr m = {.msg_iov = &iov, .msg_iovlen = 1};
	struct cmsghdr *h;

	if (fd < 0)
		return send(c->fd, iov.iov_base, iov.iov_len, MSG_NOSIGNAL | MSG_DONTWAIT);
	memset(&ctl, 0, sizeof(ctl));
	m.msg_control = ctl.buf;
	m.msg_controllen = sizeof(ctl.buf);
	h = CMSG_FIRSTHDR(&m);
	h->cmsg_level = SOL_SOCKET;
	h->cmsg_type = SCM_RIGHTS;
	h->cmsg_len = CMSG_LEN(sizeof(int));
	memcpy(CMSG_DATA(h), &fd, sizeof(int));
	return sendmsg(c->fd, &m, MSG_NOSIGNAL | MSG_DONTWAIT);
}

/*
 * Write the send buffer, handling events meanwhile and the waiting ones
 * after; fd (when >= 0) travels with its first byte, once.
 */
static int write_out(struct rd_conn *c, int fd)
{
	size_t done = 0;
	ssize_t n;
	int ret;

	while (!c->fatal && done < c->out_len) {
		n = send_from(c, done, done ? -1 : fd);
		if (n > 0) {
			done += (size_t)n;
			continue;
		}
		if (errno == EINTR)
			continue;
		if (errno == EPIPE || errno == ECONNRESET)
			return hung_up(c);
		if (errno != EAGAIN)
			return conn_fail(c, -errno);
		ret = wait_writable(c);
		if (ret < 0)
			return ret;
	}
	c->out_len = 0;
	/* take waiting events (PRESENTED, refusals) so the daemon's queue for us stays short */
	if (!c->fatal)
		events_read(c);
	return c->fatal;
}

int conn_flush(struct rd_conn *c)
{
	return write_out(c, -1);
}

/* Room for n more bytes in the send buffer, writing the batch out if full. */
static int reserve(struct rd_conn *c, size_t n)
{
	size_t cap;
	uint8_t *p;
	int ret;

	if (c->out_len + n > CONN_BATCH_BYTES && c->out_len) {
		ret = conn_flush(c);
		if (ret < 0)
			return ret;
	}
	if (n <= c->out_cap - c->out_len)
		return 0;
	/* doubling from one batch: only a request bigger than a batch grows it past one */
	cap = proto_buffer_grow(c->out_cap, c->out_len + n, CONN_BATCH_BYTES);
	p = realloc(c->out, cap);
	if (!p)
		return -ENOMEM;
	c->out = p;
	c->out_cap = cap;
	return 0;
}

int conn_reserve(struct rd_conn *c, size_t n)
{
	if (c->fatal)
		return c->fatal;
	return reserve(c, n);
}

int conn_queue(struct rd_conn *c, uint16_t opcode, uint16_t flags,
	       const void *payload, size_t payload_len,
	       const void *tail, size_t tail_len)
{
	size_t size;
	int ret;

	if (c->fatal)
		return c->fatal;
	if (payload_len > PROTO_MAX_MESSAGE || tail_len > PROTO_MAX_MESSAGE)
		return -E2BIG;
	size = proto_message_size(payload_len, tail_len);
	if (size > PROTO_MAX_MESSAGE)
		return -E2BIG;
	ret = reserve(c, size);
	if (ret < 0)
		return ret;
	c->out_len += proto_encode(c->out + c->out_len, c->out_cap - c->out_len,
				   opcode, flags, payload, payload_len, tail, tail_len);
	c->requests++;
	return 0;
}

int conn_queue_fd(struct rd_conn *c, uint16_t opcode, const void *payload, size_t len, int fd)
{
	int ret = conn_flush(c);

	if (ret < 0)
		return ret;
	ret = conn_queue(c, opcode, 0, payload, len, NULL, 0);
	if (ret < 0)
		return ret;
	return write_out(c, fd);
}

static bool welcomed(const struct rd_conn *c)
{
	return c->welcomed || c->refused;
}

static int handshake(struct rd_conn *c)
{
	struct proto_hello hello = { PROTO_VERSION };
	int ret;

	ret = conn_queue(c, PROTO_HELLO, 0, &hello, sizeof(hello), NULL, 0);
	if (ret < 0)
		return ret;
	ret = events_wait(c, welcomed, RD_CONNECT_TIMEOUT_MS);
	if (ret < 0)
		return ret;
	if (c->refused)
		return events_refusal_errno(c->error.code);
	if (c->info.version != PROTO_VERSION)
		return -EPROTONOSUPPORT;
	return 0;
}

int rd_connect_fd(int fd, struct rd_conn **conn)
{
	struct rd_conn *c;
	int flags = fcntl(fd, F_GETFL);
	int ret;

	if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
		ret = -errno;
		close(fd);
		return ret;
	}
	c = calloc(1, sizeof(*c));
	if (!c) {
		close(fd);
		return -ENOMEM;
	}
	c->fd = fd;
	ret = handshake(c);
	if (ret < 0) {
		c->out_len = 0;
		rd_disconnect(c);
		return ret;
	}
	*conn = c;
	return 0;
}

int rd_connect(const char *path, struct rd_conn **conn)
{
	struct sockaddr_un addr = { .sun_family = AF_UNIX };
	int fd, ret;

	if (!path)
		path = getenv("RASTERD_SOCKET");
	if (!path || !*path)
		path = RD_DEFAULT_SOCKET;
	if (strlen(path) >= sizeof(addr.sun_path))
		return -ENAMETOOLONG;
	strcpy(addr.sun_path, path);
	fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
	if (fd < 0)
		return -errno;
	if (connect(fd, (struct sockaddr *)&addr, sizeof(addr)) < 0) {
		ret = -errno;
		close(fd);
		return ret;
	}
	return rd_connect_fd(fd, conn);
}

void rd_disconnect(struct rd_conn *c)
{
	if (!c)
		return;
	conn_flush(c);
	close(c->fd);
	free(c->out);
	free(c->in);
	free(c->scratch);
	panel_finish(c);
	free(c);
}

const struct rd_info *rd_info(const struct rd_conn *c)
{
	return &c->info;
}

int rd_fd(const struct rd_conn *c)
{
	return c->fd;
}

int rd_flush(struct rd_conn *c)
{
	return conn_flush(c);
}

uint32_t rd_last_request(const struct rd_conn *c)
{
	return c->requests;
}
