/* SPDX-License-Identifier: MIT */
/* Carrying out decoded requests on a connection's state and layer. */
#ifndef REQUEST_H
#define REQUEST_H

#include "conn.h"
#include "proto.h"

/* Carry out request number c->requests; failures are answered by ERROR. */
void request_dispatch(struct conn *c, const struct proto_request *req);

/* Queue the next snapshot band if the event queue has room; true when one was queued. */
bool request_snapshot_band(struct conn *c);

#endif
