/* SPDX-License-Identifier: MIT */
/*
 * A fake GUD display for the stock libusb, in the test's own process: a
 * umockdev testbed holds its sysfs device (the descriptors attribute that
 * libusb reads) and its usbfs node, whose ioctls (URBs submitted, reaped,
 * discarded; claims, halts, driver detach) this file serves from a device
 * model. It answers GUD's control requests, checks every SET as a device
 * would (STATE_CHECK against its modes and formats, SET_BUFFER against the
 * mode and its buffer), and decodes the pixels of each bulk OUT (LZ4 raw
 * blocks too) into a framebuffer in the committed format. Faults can be
 * armed for the next flushes: an error status, a stall, a short write, a
 * transfer held until the host gives up on it, the device vanishing.
 *
 * umockdev serves the ioctls on a thread of its own: every accessor here
 * takes the fake's lock.
 */
#ifndef FAKE_GUD_H
#define FAKE_GUD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <umockdev.h>

#include "backends/gud_wire.h"

struct fake_gud_model {
	uint16_t vid, pid;
	uint8_t formats[GUD_FORMATS_MAX];
	size_t nformats;
	struct gud_display_mode modes[4];
	size_t nmodes;
	uint32_t flags;	     /* GUD_DISPLAY_FLAG_* */
	uint8_t compression; /* GUD_COMPRESSION_LZ4 or 0 */
	uint32_t max_buffer_size;
	bool backlight;	    /* offers GUD_PROPERTY_BACKLIGHT_BRIGHTNESS */
	bool kernel_driver; /* a kernel driver is bound to the interface */
};

enum fake_fault {
	FAKE_STATUS_ERROR, /* the GET_STATUS after a SET_BUFFER says ERROR */
	FAKE_STALL_BULK,   /* a bulk OUT ends in a stall, nothing taken */
	FAKE_SHORT_WRITE,  /* a bulk OUT takes half its bytes */
	FAKE_HOLD_BULK,	   /* a bulk OUT never completes (until discarded) */
	FAKE_VANISH_BULK,  /* the device is unplugged during a bulk OUT */
	FAKE_STATUS_BUSY,  /* GET_STATUS says BUSY (before the real answer) */
	FAKE_FAULTS
};

struct fake_gud_stats {
	unsigned set_buffers, bulks, lz4_bands, status_requests, clear_halts, discards;
	uint64_t bulk_bytes;
	bool committed, controller_on, display_on, detached;
	unsigned brightness;
	uint8_t format;
	uint32_t width, height;
};

struct fake_gud;

/* A fake on bus 1 at address addr, its device added to tb. NULL on failure. */
struct fake_gud *fake_gud_new(UMockdevTestbed *tb, const struct fake_gud_model *m, unsigned addr);
void fake_gud_free(struct fake_gud *f);

/* The next count bulk OUTs (or status answers) get fault. */
void fake_gud_arm(struct fake_gud *f, enum fake_fault fault, unsigned count);
/* Take the device off the bus: its node answers ENODEV, its sysfs entry goes. */
void fake_gud_unplug(struct fake_gud *f);
/* Back on the bus at a new address (a fresh framebuffer, as after a power cycle). */
void fake_gud_replug(struct fake_gud *f, unsigned addr);

void fake_gud_stats(struct fake_gud *f, struct fake_gud_stats *out);
/* A copy of the framebuffer (gud_format_pitch of the width a row); its byte count in *size. */
uint8_t *fake_gud_framebuffer(struct fake_gud *f, size_t *size);

#endif
