/* SPDX-License-Identifier: MIT */
/*
 * A GUD display on libusb, synchronously: finding it, claiming its
 * interface (a bound kernel driver detached), probing it (DESCRIPTOR,
 * FORMATS, PROPERTIES, CONNECTORS, each connector's STATUS and MODES),
 * choosing its mode and format, enabling it, and the control requests the
 * backend sends between flushes. Every SET honours STATUS_ON_SET (GET_STATUS
 * after it; BUSY asked again, up to GUD_BUSY_POLLS times 1 ms apart); a
 * stall asks GET_STATUS and logs it; a timeout (5 s) is tried once more.
 *
 * Format choice, when none is asked for: the most colour first, the fewest
 * bytes among equals: RGB888, XRGB8888, ARGB8888, RGB565, RGB332, R8,
 * XRGB1111, R1. Mode: the asked size, else the one flagged preferred, else
 * the first.
 */
#ifndef GUD_DEVICE_H
#define GUD_DEVICE_H

#include <stdbool.h>
#include <stdint.h>
#include <libusb.h>

#include "gud_wire.h"
#include "spec.h"

#define GUD_BUSY_POLLS 100

struct gud_device {
	libusb_device_handle *handle; /* NULL while there is none */
	uint16_t vid, pid;
	uint8_t bus, addr, iface, ep_out;
	struct gud_display_descriptor desc;
	uint8_t connector;
	struct gud_display_mode mode;
	uint8_t format; /* chosen, enum gud_format */
	bool has_backlight;
	unsigned brightness; /* 0 .. 100, when has_backlight */
	bool quiet;	     /* a rescan: its failures are logged at debug level */
};

/*
 * Find, claim and probe the display want names (any VID:PID or BUS.ADDR,
 * else the first GUD interface of the known ids); only_vid and only_pid,
 * when not 0, narrow the search to a device seen before. quiet: log
 * failures at debug level (rescans). 0 or -errno; on failure nothing stays
 * open.
 */
int gud_device_open(struct gud_device *d, libusb_context *ctx, const struct gud_spec *want,
		    uint16_t only_vid, uint16_t only_pid, bool quiet);
/* Disable (when still there), release and close; NULL handle safe. */
void gud_device_close(struct gud_device *d, bool disable);

/* STATE_CHECK (with the backlight when it has one), CONTROLLER_ENABLE, COMMIT, DISPLAY_ENABLE(on).
 */
int gud_device_enable(struct gud_device *d, bool display_on);
int gud_device_display(struct gud_device *d, bool on);
int gud_device_set_brightness(struct gud_device *d, unsigned percent);
/* GET_STATUS, BUSY asked again: enum gud_status or -errno. */
int gud_device_status(struct gud_device *d);

/* A libusb error as -errno. */
int gud_errno(int libusb_error);

#endif
