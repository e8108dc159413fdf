/* SPDX-License-Identifier: MIT */
/* systemd's socket activation and readiness notification (or their plain protocols). */
#ifndef SYSTEMD_H
#define SYSTEMD_H

/*
 * The listening socket systemd passed (LISTEN_FDS / LISTEN_PID, first fd),
 * or -ENOENT when not socket-activated. Consumes the environment variables.
 */
int systemd_listen_fd(void);

/* Tell the service manager (NOTIFY_SOCKET) a state such as "READY=1"; no-op without one. */
void systemd_notify(const char *state);

#endif
