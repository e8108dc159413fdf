/* SPDX-License-Identifier: MIT */
/*
 * The transport of one client: a non-blocking socket with a fixed input
 * buffer (one largest message) framed by the message header, and a bounded
 * queue of events. It knows messages, not what they ask for: the client
 * (session.h) takes the complete messages one by one and queues the events
 * it answers with.
 *
 * Memory per client (reported in WELCOME as max_client_memory) is the
 * input buffer, the event queue bound and what the client holds besides
 * (its layer's surfaces, a pending snapshot copy): conn_memory() of that
 * may not pass CONN_MAX_MEMORY. An event queue that would pass
 * CONN_OUT_MAX (a client that does not read its events) marks the
 * connection dead. EOF on the read side (the peer shut its write side or
 * is gone) only ends reading: what was received is still taken, and events
 * are still sent, until the client closes the connection.
 *
 * Descriptors passed with SCM_RIGHTS wait in a FIFO of CONN_MAX_FDS,
 * each with the bytes of the stream the read that brought it returned
 * (the kernel attaches them to the first byte of the sendmsg() that sent
 * them, and a read stops after the data that carries descriptors): a
 * message that needs one (TEXTURE_MEMFD) takes the oldest that may have
 * come with it, and one whose bytes have all been consumed by other
 * messages is closed, as are those past the FIFO's bound, those of a
 * truncated control message (more than CONN_MAX_FDS in one sendmsg) and
 * those left when the connection goes. While the FIFO is full and a
 * complete message is waiting, the socket is not read, so a client that
 * sends descriptors faster than its requests are carried out loses none.
 * Owned by its client.
 */
#ifndef CONN_H
#define CONN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "proto.h"

#define CONN_IN_SIZE PROTO_MAX_MESSAGE
#define CONN_OUT_MAX (256u << 10)
#define CONN_MAX_MEMORY (64u << 20)
/* Descriptors received and not yet taken; also the most one sendmsg() may pass. */
#define CONN_MAX_FDS 4

/* Room for any ERROR event: proto_message_size() of the payload and the longest text. */
#define CONN_ERROR_MAX                                                                             \
	(sizeof(struct proto_header) + sizeof(struct proto_error_event) + PROTO_MAX_ERROR_TEXT + 3)

/* A descriptor received, and the stream bytes [begin, end) the read that brought it returned. */
struct conn_fd {
	int fd;
	uint64_t begin, end;
};

struct conn {
	int fd;
	pid_t pid;
	uid_t uid;
	uint32_t events; /* epoll interest now */
	bool dead;	 /* destroyed at the end of the loop turn */
	bool eof;	 /* the peer sends no more: nothing left to read */

	uint8_t *in;	       /* CONN_IN_SIZE bytes, 4-byte aligned */
	size_t in_pos, in_len; /* in[in_pos, in_len) is not consumed yet */
	uint64_t consumed;     /* bytes of the stream consumed: in[in_pos]'s place in it */
	struct conn_fd fds[CONN_MAX_FDS]; /* oldest first */
	uint32_t nfds;
	uint8_t *out;
	size_t out_len, out_cap;
};

/* Take over a connected socket fd: NULL (fd closed) on failure. */
struct conn *conn_create(int fd);
void conn_destroy(struct conn *c); /* NULL-safe; closes the fd */

/* The socket is readable / writable: read (up to EOF) or send what can be done now. */
void conn_read(struct conn *c);
void conn_flush(struct conn *c);

/* Whether the input starts with a complete message, or with a broken header. */
bool conn_has_message(const struct conn *c);

/*
 * The complete message at the head of the input: true and its header in
 * *h (the message is in[in_pos, in_pos + h->size)); false when it has not
 * all arrived yet, or the header is broken (then the connection is dead).
 */
bool conn_next(struct conn *c, struct proto_header *h);

/* Close the descriptors that came with messages consumed now (none is left to take them). */
void conn_expire_fds(struct conn *c);

/* The message conn_next() gave (size bytes) is done with. */
static inline void conn_consume(struct conn *c, size_t size)
{
	c->in_pos += size;
	c->consumed += size;
	if (c->nfds)
		conn_expire_fds(c);
}

/*
 * The oldest descriptor that may have come with the message at the
 * input's head (size bytes), now the caller's to close; -1 when none did.
 */
int conn_take_fd(struct conn *c, size_t size);

/*
 * Move what is not consumed to the buffer's start when that is cheap or
 * needed (the first message does not fit where it is); call after a batch.
 */
void conn_compact(struct conn *c);

/* Queue an event; over CONN_OUT_MAX marks the connection dead. */
void conn_send(struct conn *c, uint16_t opcode, uint16_t flags, const void *payload, size_t len,
	       const void *tail, size_t tail_len);
/* Queue ERROR {request, code, text}; the text is cut at PROTO_MAX_ERROR_TEXT bytes. */
void conn_send_error(struct conn *c, uint32_t request, uint32_t code, const char *text);

/*
 * Encode ERROR {request, code, text} into buf (CONN_ERROR_MAX bytes), the
 * text cut like conn_send_error's: the message's size.
 */
size_t conn_encode_error(uint8_t *buf, uint32_t request, uint32_t code, const char *text);

/* Tell a socket that may not become a connection why (ERROR {0, code, text}), then close it. */
void conn_refuse(int fd, uint32_t code, const char *text);

/*
 * The epoll interest the transport needs now: EPOLLIN until EOF, unless
 * the input is full or the descriptor FIFO is and a message waits;
 * EPOLLOUT while events are queued.
 */
uint32_t conn_wanted_events(const struct conn *c);

/* Bytes of memory a connection holds with held bytes of client state beside its buffers. */
uint64_t conn_memory(uint64_t held);

#endif
