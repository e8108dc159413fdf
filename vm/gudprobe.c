// SPDX-License-Identifier: MIT
/*
 * A GUD host written by hand over libusb, to prove vm/gudemu.c without
 * rasterd: it probes the display, enables it in XRGB8888 at its preferred
 * mode, flushes the whole frame uncompressed (in bands when the device's
 * buffer is smaller) and one rectangle LZ4 compressed, then sends requests
 * the device must refuse. One "ok - WHAT" / "not ok - WHAT" line per check;
 * the exit status is 1 when one failed. "gudprobe find" only opens the
 * display (with a libusb context of its own) and closes it again.
 *
 * The frame: pixel (x, y) = RGB((7x) & 255, (5y) & 255, (3(x+y)) & 255),
 * then PROBE_RECT filled with RGB(255 - ((7x) & 255), (2y) & 255, 0x40),
 * both in screen coordinates.
 * usage: gudprobe [find]
 */
#include <errno.h>
#include <libusb.h>
#include <lz4.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "backends/gud_wire.h"

#define PROBE_X 100u
#define PROBE_Y 60u
#define PROBE_W 200u
#define PROBE_H 100u

struct dev {
	libusb_device_handle *h;
	uint8_t intf, ep;
	struct gud_display_descriptor desc;
	struct gud_display_mode mode;
	uint32_t width, height;
};

static int failed;

static bool check(bool ok, const char *what)
{
	printf("%s - %s\n", ok ? "ok" : "not ok", what);
	fflush(stdout);
	failed |= !ok;
	return ok;
}

static int get(struct dev *d, uint8_t req, uint16_t value, void *data, uint16_t len)
{
	return libusb_control_transfer(d->h, GUD_REQTYPE_IN, req, value, d->intf, data, len,
				       GUD_CONTROL_TIMEOUT_MS);
}

/* A SET request, then the status the device gives it. */
static int set(struct dev *d, uint8_t req, const void *data, uint16_t len)
{
	uint8_t status;
	int n = libusb_control_transfer(d->h, GUD_REQTYPE_OUT, req, 0, d->intf, (void *)data, len,
					GUD_CONTROL_TIMEOUT_MS);

	if (n != len)
		return n < 0 ? n : -EIO;
	n = get(d, GUD_REQ_GET_STATUS, 0, &status, 1);
	return n == 1 ? status : n < 0 ? n : -EIO;
}

static int open_dev(struct dev *d)
{
	struct libusb_config_descriptor *cfg;

	for (int i = 0; i < 100 && !d->h; i++) {
		d->h = libusb_open_device_with_vid_pid(NULL, GUD_VID_LINUX_GADGET,
						       GUD_PID_LINUX_GADGET);
		if (!d->h)
			usleep(100000);
	}
	if (!d->h || libusb_get_active_config_descriptor(libusb_get_device(d->h), &cfg))
		return -ENODEV;
	int ret = -ENODEV;

	for (int i = 0; i < cfg->bNumInterfaces && ret; i++) {
		const struct libusb_interface_descriptor *a = &cfg->interface[i].altsetting[0];

		if (a->bInterfaceClass != GUD_INTERFACE_CLASS)
			continue;
		for (int j = 0; j < a->bNumEndpoints && ret; j++) {
			const struct libusb_endpoint_descriptor *ep = &a->endpoint[j];

			if ((ep->bmAttributes & 3) == LIBUSB_TRANSFER_TYPE_BULK &&
			    !(ep->bEndpointAddress & LIBUSB_ENDPOINT_IN)) {
				d->intf = a->bInterfaceNumber;
				d->ep = ep->bEndpointAddress;
				ret = 0;
			}
		}
	}
	libusb_free_config_descriptor(cfg);
	return ret ? ret : libusb_claim_interface(d->h, d->intf);
}

static void probe(struct dev *d)
{
	uint8_t formats[GUD_FORMATS_MAX], status = 0xff;
	struct gud_connector conn[2];
	struct gud_display_mode modes[GUD_MODES_MAX];
	int n;

	n = get(d, GUD_REQ_GET_DESCRIPTOR, 0, &d->desc, sizeof(d->desc));
	check(n == sizeof(d->desc) && d->desc.magic == GUD_DISPLAY_MAGIC &&
		      d->desc.version == GUD_DISPLAY_VERSION,
	      "descriptor: 30 bytes, GUD magic and version 1");
	n = get(d, GUD_REQ_GET_FORMATS, 0, formats, sizeof(formats));
	check(n > 0 && memchr(formats, GUD_FORMAT_XRGB8888, (size_t)n), "formats offer XRGB8888");
	n = get(d, GUD_REQ_GET_CONNECTORS, 0, conn, sizeof(conn));
	check(n == sizeof(conn[0]) && conn[0].type == GUD_CONNECTOR_PANEL, "one panel connector");
	n = get(d, GUD_REQ_GET_CONNECTOR_STATUS, 0, &status, 1);
	check(n == 1 && (status & GUD_CONNECTOR_STATUS_MASK) == GUD_CONNECTOR_STATUS_CONNECTED,
	      "connector connected");
	n = get(d, GUD_REQ_GET_CONNECTOR_MODES, 0, modes, sizeof(modes));
	check(n >= (int)sizeof(modes[0]) && n % sizeof(modes[0]) == 0 &&
		      modes[0].flags & GUD_MODE_FLAG_PREFERRED,
	      "modes, the first preferred");
	d->mode = modes[0];
	d->width = modes[0].hdisplay;
	d->height = modes[0].vdisplay;
	n = get(d, 0x7f, 0, &status, 1);
	check(n == LIBUSB_ERROR_PIPE, "an unknown request stalls");
	n = get(d, GUD_REQ_GET_CONNECTOR_MODES, 1, modes, sizeof(modes));
	check(n == LIBUSB_ERROR_PIPE, "a connector that does not exist stalls");
}

static void enable(struct dev *d)
{
	struct gud_state s = {.mode = d->mode, .format = GUD_FORMAT_XRGB8888, .connector = 0};
	uint8_t on = 1;

	s.mode.hdisplay++;
	check(set(d, GUD_REQ_SET_STATE_CHECK, &s, sizeof(s)) == GUD_STATUS_INVALID_PARAMETER,
	      "STATE_CHECK of a mode not offered: INVALID_PARAMETER");
	s.mode = d->mode;
	s.format = GUD_FORMAT_R1 + 0x70; /* no such format */
	check(set(d, GUD_REQ_SET_STATE_CHECK, &s, sizeof(s)) == GUD_STATUS_INVALID_PARAMETER,
	      "STATE_CHECK of a format not offered: INVALID_PARAMETER");
	s.format = GUD_FORMAT_XRGB8888;
	check(set(d, GUD_REQ_SET_STATE_CHECK, &s, sizeof(s)) == GUD_STATUS_OK &&
		      set(d, GUD_REQ_SET_CONTROLLER_ENABLE, &on, 1) == GUD_STATUS_OK &&
		      set(d, GUD_REQ_SET_STATE_COMMIT, NULL, 0) == GUD_STATUS_OK &&
		      set(d, GUD_REQ_SET_DISPLAY_ENABLE, &on, 1) == GUD_STATUS_OK,
	      "enabled: STATE_CHECK, CONTROLLER_ENABLE, STATE_COMMIT, DISPLAY_ENABLE");
}

/* SET_BUFFER then the bulk OUT: the status, or a negative libusb error. */
static int flush(struct dev *d, struct gud_set_buffer b, const uint8_t *px, bool lz4)
{
	uint8_t *wire = (uint8_t *)px;
	int sent, st;

	if (lz4) {
		wire = malloc((size_t)LZ4_compressBound((int)b.length));
		int n = wire ? LZ4_compress_default((const char *)px, (char *)wire, (int)b.length,
						    LZ4_compressBound((int)b.length))
			     : 0;

		if (n <= 0) {
			free(wire);
			return -ENOMEM;
		}
		b.compression = GUD_COMPRESSION_LZ4;
		b.compressed_length = (uint32_t)n;
	}
	st = set(d, GUD_REQ_SET_BUFFER, &b, sizeof(b));
	if (st == GUD_STATUS_OK) {
		int len = (int)(lz4 ? b.compressed_length : b.length);
		int r = libusb_bulk_transfer(d->h, d->ep, wire, len, &sent, GUD_BULK_TIMEOUT_MS);

		st = r ? r : sent == len ? 0 : -EIO;
	}
	if (wire != px)
		free(wire);
	return st;
}

static uint32_t pattern(uint32_t x, uint32_t y, bool rect)
{
	if (rect)
		return (255 - ((7 * x) & 255)) << 16 | ((2 * y) & 255) << 8 | 0x40;
	return ((7 * x) & 255) << 16 | ((5 * y) & 255) << 8 | ((3 * (x + y)) & 255);
}

/* Pixels of the rectangle, tightly packed XRGB8888. */
static uint32_t *fill(uint32_t x0, uint32_t y0, uint32_t w, uint32_t h, bool rect)
{
	uint32_t *px = malloc((size_t)w * h * 4);

	for (uint32_t y = 0; px && y < h; y++)
		for (uint32_t x = 0; x < w; x++)
			px[y * w + x] = pattern(x0 + x, y0 + y, rect);
	return px;
}

static void flushes(struct dev *d)
{
	uint32_t pitch = d->width * 4;
	uint32_t band = d->desc.max_buffer_size ? d->desc.max_buffer_size / pitch : d->height;
	uint32_t *px = fill(0, 0, d->width, d->height, false);
	bool ok = px && band > 0;

	for (uint32_t y = 0; ok && y < d->height; y += band) {
		uint32_t h = d->height - y < band ? d->height - y : band;
		struct gud_set_buffer b = {0, y, d->width, h, pitch * h, 0, 0};

		ok = flush(d, b, (uint8_t *)(px + y * d->width), false) == 0;
	}
	free(px);
	check(ok, "the whole frame flushed uncompressed");
	if (d->desc.compression & GUD_COMPRESSION_LZ4) {
		struct gud_set_buffer b = {
			PROBE_X, PROBE_Y, PROBE_W, PROBE_H, PROBE_W * PROBE_H * 4, 0, 0};

		px = fill(PROBE_X, PROBE_Y, PROBE_W, PROBE_H, true);
		check(px && flush(d, b, (uint8_t *)px, true) == 0,
		      "a rectangle flushed LZ4 compressed");
		free(px);
	}
	/* What a device that wrongly took these would be sent. */
	static uint8_t junk[800];
	struct gud_set_buffer out = {d->width - 10, 0, 20, 10, 800, 0, 0};
	struct gud_set_buffer wrong = {0, 0, 10, 10, 399, 0, 0};
	struct gud_set_buffer huge = {0, 0, UINT32_MAX, 2, 8, 0, 0};

	check(flush(d, out, junk, false) == GUD_STATUS_INVALID_PARAMETER,
	      "a rectangle beyond the mode: INVALID_PARAMETER");
	check(flush(d, wrong, junk, false) == GUD_STATUS_INVALID_PARAMETER,
	      "a length not matching the rectangle: INVALID_PARAMETER");
	check(flush(d, huge, junk, false) == GUD_STATUS_INVALID_PARAMETER,
	      "a width that overflows: INVALID_PARAMETER");
}

int main(int argc, char **argv)
{
	struct dev d = {0};
	bool find = argc == 2 && !strcmp(argv[1], "find");

	if ((argc != 1 && !find) || libusb_init(NULL)) {
		fprintf(stderr, "usage: gudprobe [find]\n");
		return 2;
	}
	if (find) {
		/* A new context finds the display: no interface claimed, nothing sent. */
		d.h = libusb_open_device_with_vid_pid(NULL, GUD_VID_LINUX_GADGET,
						      GUD_PID_LINUX_GADGET);
		check(d.h != NULL, "a new libusb context finds 1d50:614d");
	} else if (check(open_dev(&d) == 0, "device 1d50:614d found, vendor interface claimed")) {
		probe(&d);
		enable(&d);
		flushes(&d);
		libusb_release_interface(d.h, d.intf);
	}
	if (d.h)
		libusb_close(d.h);
	libusb_exit(NULL);
	return failed;
}
