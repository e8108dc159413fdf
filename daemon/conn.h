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
 * are still sent, until the client closes the connection. Owned by its
 * client.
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

/* Room for any ERROR event: proto_message_size() of the payload and the longest text. */
#define CONN_ERROR_MAX                                                                             \
	(sizeof(struct proto_header) + sizeof(struct proto_error_event) + PROTO_MAX_ERROR_TEXT + 3)

struct conn {
	int fd;
	pid_t pid;
	uid_t uid;
	uint32_t events; /* epoll interest now */
	bool dead;	 /* destroyed at the end of the loop turn */
	bool eof;	 /* the peer sends no more: nothing left to read */

	uint8_t *in;	       /* CONN_IN_SIZE bytes, 4-byte aligned */
	size_t in_pos, in_len; /* in[in_pos, in_len) is not consumed yet */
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

/* The message conn_next() gave (size bytes) is done with. */
static inline void conn_consume(struct conn *c, size_t size)
{
	c->in_pos += size;
}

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

/* The epoll interest the transport needs now (EPOLLIN until EOF, EPOLLOUT). */
uint32_t conn_wanted_events(const struct conn *c);

/* Bytes of memory a connection holds with held bytes of client state beside its buffers. */
uint64_t conn_memory(uint64_t held);

#endif
