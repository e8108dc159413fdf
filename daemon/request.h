/* SPDX-License-Identifier: MIT */
/* Carrying out decoded requests on a connection's state and layer. */
#ifndef REQUEST_H
#define REQUEST_H

#include "conn.h"
#include "proto.h"

/*
 * Carry out request number c->requests; failures are answered by ERROR.
 * False when only a band of a long draw was done (band.h): the same
 * request is to be dispatched again, in a later loop turn.
 */
bool request_dispatch(struct conn *c, const struct proto_request *req);

/* Queue the next snapshot band if the event queue has room; true when one was queued. */
bool request_snapshot_band(struct conn *c);

#endif
