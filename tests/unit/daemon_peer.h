/* SPDX-License-Identifier: MIT */
/*
 * The client end of a socketpair for the daemon's unit tests: reads back
 * the events the daemon's code sent, decoded with proto.
 */
#ifndef TESTS_DAEMON_PEER_H
#define TESTS_DAEMON_PEER_H

#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "proto.h"

/*
 * The next event on fd within about a second: true and *ev, pointing into
 * buf (4-byte aligned, cap bytes); false when none arrived or it is bad.
 * Reads exactly the event, so the next call finds the next one.
 */
static inline bool peer_event(int fd, uint8_t *buf, size_t cap, struct proto_event *ev)
{
	struct proto_header h;
	size_t len = 0, want = sizeof(h);

	for (int i = 0; i < 1000 && len < want; i++) {
		ssize_t n = recv(fd, buf + len, want - len, MSG_DONTWAIT);

		if (n > 0)
			len += (size_t)n;
		else
			usleep(1000);
		if (len == sizeof(h) && want == sizeof(h)) {
			memcpy(&h, buf, sizeof(h));
			if (h.size < sizeof(h) || h.size > cap)
				return false;
			want = h.size;
		}
	}
	return len == want && want > sizeof(h) && proto_decode_event(buf, len, ev) == 0;
}

#endif
