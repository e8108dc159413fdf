/* SPDX-License-Identifier: MIT */
/* Connection I/O: bounded buffers, framing, passed descriptors, event queue. */
#include <errno.h>
#include <stdalign.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "conn.h"
#include "log.h"

/* Bytes read per readable event, so one busy client cannot hog a turn. */
#define CONN_READ_CHUNK (64u << 10)

static void peer_credentials(struct conn *c)
{
	struct ucred cred;
	socklen_t len = sizeof(cred);

	if (getsockopt(c->fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) {
		c->pid = cred.pid;
		c->uid = cred.uid;
	}
}

struct conn *conn_create(int fd)
{
	struct conn *c = calloc(1, sizeof(*c));

	if (!c || !(c->in = malloc(CONN_IN_SIZE))) {
		free(c);
		close(fd);
		return NULL;
	}
	c->fd = fd;
	c->pid = -1;
	peer_credentials(c);
	log_debug("client pid %d uid %u connected", (int)c->pid, (unsigned)c->uid);
	return c;
}

void conn_destroy(struct conn *c)
{
	if (!c)
		return;
	log_debug("client pid %d disconnected", (int)c->pid);
	for (uint32_t i = 0; i < c->nfds; i++)
		close(c->fds[i].fd);
	close(c->fd);
	free(c->in);
	free(c->out);
	free(c);
}

/* Whether reading waits: the descriptor FIFO is full and a message that may take one waits. */
static bool fds_full(const struct conn *c)
{
	return c->nfds == CONN_MAX_FDS && conn_has_message(c);
}

/* Queue the descriptors of a read that returned the stream bytes [begin, end). */
static void take_rights(struct conn *c, struct msghdr *msg, uint64_t begin, uint64_t end)
{
	for (struct cmsghdr *h = CMSG_FIRSTHDR(msg); h; h = CMSG_NXTHDR(msg, h)) {
		size_t n = (h->cmsg_len - CMSG_LEN(0)) / sizeof(int);
		const uint8_t *data = CMSG_DATA(h);

		if (h->cmsg_level != SOL_SOCKET || h->cmsg_type != SCM_RIGHTS)
			continue;
		for (size_t i = 0; i < n; i++) {
			int fd;

			memcpy(&fd, data + i * sizeof(fd), sizeof(fd));
			if (!(msg->msg_flags & MSG_CTRUNC) && c->nfds < CONN_MAX_FDS) {
				c->fds[c->nfds++] = (struct conn_fd){fd, begin, end};
				continue;
			}
			log_debug("client pid %d: a passed descriptor closed (%s)", (int)c->pid,
				  msg->msg_flags & MSG_CTRUNC ? "too many in one message"
							      : "too many waiting");
			close(fd);
		}
	}
}

void conn_read(struct conn *c)
{
	size_t room = CONN_IN_SIZE - c->in_len;
	alignas(struct cmsghdr) uint8_t ctl[CMSG_SPACE(CONN_MAX_FDS * sizeof(int))];
	struct iovec iov;
	struct msghdr msg = {.msg_iov = &iov, .msg_iovlen = 1};
	uint64_t begin = c->consumed + (c->in_len - c->in_pos);
	ssize_t n;

	if (room > CONN_READ_CHUNK)
		room = CONN_READ_CHUNK;
	if (room == 0 || c->dead || c->eof || fds_full(c))
		return;
	iov = (struct iovec){c->in + c->in_len, room};
	msg.msg_control = ctl;
	msg.msg_controllen = sizeof(ctl);
	n = recvmsg(c->fd, &msg, MSG_DONTWAIT | MSG_CMSG_CLOEXEC);
	if (n >= 0)
		take_rights(c, &msg, begin, begin + (size_t)n);
	if (n > 0) {
		c->in_len += (size_t)n;
	} else if (n == 0) {
		log_debug("client pid %d: end of its requests", (int)c->pid);
		c->eof = true;
	} else if (errno != EAGAIN && errno != EINTR) {
		c->dead = true;
	}
}

/* Drop the oldest descriptor from the FIFO. */
static void fds_shift(struct conn *c)
{
	memmove(c->fds, c->fds + 1, (c->nfds - 1) * sizeof(c->fds[0]));
	c->nfds--;
}

void conn_expire_fds(struct conn *c)
{
	/* a read's data ends after its descriptors' first byte: consumed past it, that message is done */
	while (c->nfds && c->fds[0].end <= c->consumed) {
		log_debug("client pid %d: a descriptor came with a message that takes none; closed",
			  (int)c->pid);
		close(c->fds[0].fd);
		fds_shift(c);
	}
}

int conn_take_fd(struct conn *c, size_t size)
{
	int fd;

	conn_expire_fds(c);
	/* one whose read began past this message came with a later one */
	if (!c->nfds || c->fds[0].begin >= c->consumed + size)
		return -1;
	fd = c->fds[0].fd;
	fds_shift(c);
	return fd;
}

void conn_flush(struct conn *c)
{
	size_t done = 0;

	while (done < c->out_len && !c->dead) {
		ssize_t n =
			send(c->fd, c->out + done, c->out_len - done, MSG_DONTWAIT | MSG_NOSIGNAL);
		if (n < 0 && (errno == EAGAIN || errno == EINTR))
			break;
		if (n < 0)
			c->dead = true;
		else
			done += (size_t)n;
	}
	if (!done)
		return; /* also before the first event, when out is still NULL */
	memmove(c->out, c->out + done, c->out_len - done);
	c->out_len -= done;
}

bool conn_has_message(const struct conn *c)
{
	size_t left = c->in_len - c->in_pos;
	struct proto_header h;

	if (left < sizeof(h))
		return false;
	memcpy(&h, c->in + c->in_pos, sizeof(h));
	return proto_check_header(&h) < 0 || left >= h.size;
}

bool conn_next(struct conn *c, struct proto_header *h)
{
	size_t left = c->in_len - c->in_pos;

	if (left < sizeof(*h))
		return false;
	memcpy(h, c->in + c->in_pos, sizeof(*h));
	if (proto_check_header(h) < 0) {
		log_warn("client pid %d: broken message header, disconnecting", (int)c->pid);
		c->dead = true;
		return false;
	}
	return left >= h->size;
}

/*
 * Whether the unconsumed input should move to the buffer's start: when
 * that moves no more than has been consumed since (so a flood of small
 * requests costs O(1) per byte, not a megabyte per batch), or when the
 * first pending message cannot be completed where it is.
 */
static bool compact_now(const struct conn *c)
{
	size_t left = c->in_len - c->in_pos;
	struct proto_header h;

	if (c->in_pos >= left)
		return true;
	if (left < sizeof(h))
		return CONN_IN_SIZE - c->in_pos < sizeof(h);
	memcpy(&h, c->in + c->in_pos, sizeof(h));
	return h.size > CONN_IN_SIZE - c->in_pos;
}

void conn_compact(struct conn *c)
{
	if (!c->in_pos || !compact_now(c))
		return;
	/* Messages are multiples of 4 bytes, so the buffer start stays aligned. */
	memmove(c->in, c->in + c->in_pos, c->in_len - c->in_pos);
	c->in_len -= c->in_pos;
	c->in_pos = 0;
}

static int reserve_out(struct conn *c, size_t need)
{
	size_t cap;
	uint8_t *out;

	if (c->out_len + need > CONN_OUT_MAX)
		return -ENOBUFS;
	cap = proto_buffer_grow(c->out_cap, c->out_len + need, 4096);
	if (cap == c->out_cap)
		return 0;
	out = realloc(c->out, cap);
	if (!out)
		return -ENOMEM;
	c->out = out;
	c->out_cap = cap;
	return 0;
}

void conn_send(struct conn *c, uint16_t opcode, uint16_t flags, const void *payload, size_t len,
	       const void *tail, size_t tail_len)
{
	if (c->dead)
		return;
	if (reserve_out(c, proto_message_size(len, tail_len)) < 0) {
		log_warn("client pid %d: event queue full, disconnecting", (int)c->pid);
		c->dead = true;
		return;
	}
	c->out_len += proto_encode(c->out + c->out_len, c->out_cap - c->out_len, opcode, flags,
				   payload, len, tail, tail_len);
}

/* ERROR's payload for text, cut at PROTO_MAX_ERROR_TEXT bytes. */
static struct proto_error_event error_event(uint32_t request, uint32_t code, const char *text)
{
	size_t len = strlen(text);

	if (len > PROTO_MAX_ERROR_TEXT)
		len = PROTO_MAX_ERROR_TEXT;
	return (struct proto_error_event){request, code, (uint32_t)len};
}

void conn_send_error(struct conn *c, uint32_t request, uint32_t code, const char *text)
{
	struct proto_error_event e = error_event(request, code, text);

	log_debug("client pid %d: request %u: %s: %s", (int)c->pid, request, proto_error_name(code),
		  text);
	conn_send(c, PROTO_ERROR, 0, &e, sizeof(e), text, e.len);
}

size_t conn_encode_error(uint8_t *buf, uint32_t request, uint32_t code, const char *text)
{
	struct proto_error_event e = error_event(request, code, text);

	return proto_encode(buf, CONN_ERROR_MAX, PROTO_ERROR, 0, &e, sizeof(e), text, e.len);
}

void conn_refuse(int fd, uint32_t code, const char *text)
{
	uint8_t msg[CONN_ERROR_MAX];
	size_t n = conn_encode_error(msg, 0, code, text);

	if (send(fd, msg, n, MSG_DONTWAIT | MSG_NOSIGNAL) < 0)
		log_debug("refused client did not take the error: %s", strerror(errno));
	close(fd);
}

uint32_t conn_wanted_events(const struct conn *c)
{
	uint32_t ev = 0;

	if (c->in_len < CONN_IN_SIZE && !c->eof && !fds_full(c))
		ev |= EPOLLIN;
	if (c->out_len)
		ev |= EPOLLOUT;
	return ev;
}

uint64_t conn_memory(uint64_t held)
{
	return CONN_IN_SIZE + CONN_OUT_MAX + held;
}
