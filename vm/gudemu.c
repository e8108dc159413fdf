// SPDX-License-Identifier: MIT
/*
 * A GUD display served through FunctionFS: the device side of the VM
 * suite's USB display tests. It answers the GUD control requests from a
 * device model given on its command line, decodes every flush (SET_BUFFER,
 * then one bulk OUT, LZ4 raw blocks decompressed) into a framebuffer file,
 * and counts what it received there, so that the host can check both.
 *
 * usage: gudemu [--mode WxH]... [--formats NAME,...] [--lz4]
 *               [--max-buffer BYTES] [--status-on-set] FFS_DIR FILE
 *
 * FFS_DIR is a mounted functionfs instance; the descriptors are written to
 * its ep0 at start, then "ready" is printed: bind the gadget to its UDC
 * only after that. "enabled" and "disabled" follow as the host plugs it in
 * and out, "display on" and "display off" as it enables the display, and
 * "buffer X,Y WxH N bytes [lz4]" for each buffer decoded, each printed once
 * the file shows it. Modes default to 640x480 (the first is preferred),
 * formats to xrgb8888 (names: r1 r8 xrgb1111 rgb332 rgb565 rgb888 xrgb8888
 * argb8888).
 *
 * FILE (a regular file or a block device) holds, little-endian:
 *
 *	offset 0: struct fb_header (below), GUDEMU_HEADER_SIZE bytes reserved
 *	offset GUDEMU_HEADER_SIZE: height rows of stride bytes, the pixels in
 *	    the committed format's byte order, the sub-byte formats widened to
 *	    one byte a pixel (R1: 0 or 255; XRGB1111: the nibble)
 *
 * It is rewritten after every decoded buffer and synced. Until a state is
 * committed, and whenever the device is unplugged (the function disabled),
 * every pixel byte is GUDEMU_POISON: a display loses its picture with its
 * power, so what the host sends after a replug must redraw all of it.
 *
 * Errors: a SET request whose data is wrong (a rectangle outside the mode,
 * a length that does not match it, an unknown mode or format) sets the
 * status GET_STATUS reports (INVALID_PARAMETER). FunctionFS acknowledges
 * OUT data once read, so such a request cannot stall afterwards (the
 * STATUS_ON_SET flag is how a host learns of it); requests that are wrong
 * from their setup packet alone (unknown, wrong length) are stalled.
 *
 * Like the rest of the project it assumes a little-endian machine, so the
 * wire structures are used as they are.
 */
#include <errno.h>
#include <fcntl.h>
#include <linux/usb/ch9.h>
#include <linux/usb/functionfs.h>
#include <lz4.h>
#include <pthread.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "backends/gud_wire.h"

#define GUDEMU_MAGIC 0x46445547u /* "GUDF" in memory order */
#define GUDEMU_HEADER_SIZE 4096u
#define GUDEMU_POISON 0x5au
#define MODES_MAX 8
#define CHUNK (64u * 1024u) /* bulk reads: a multiple of any max packet size */

struct fb_header {
	uint32_t magic;
	uint32_t header_size;	/* offset of the pixels */
	uint32_t width, height; /* of the committed mode, 0 before one */
	uint32_t format;	/* enum gud_format committed, 0 before one */
	uint32_t stride;	/* bytes per row in the file */
	uint32_t enabled;	/* DISPLAY_ENABLE(1) seen since the last enable of the function */
	uint32_t connects;	/* times the function was enabled (plugged in) */
	uint64_t buffers;	/* SET_BUFFER + bulk OUT pairs decoded */
	uint64_t lz4_buffers;	/* of those, LZ4 compressed */
	uint64_t pixels;	/* pixels written, the sum of the rectangles' areas */
	uint64_t wire_bytes;	/* bulk OUT bytes of the decoded buffers */
	uint64_t rejected;	/* SET requests answered with an error status */
	uint64_t bad_data;	/* bulk transfers short or not decompressing to length */
	uint64_t commits;	/* SET_STATE_COMMITs applied */
	uint64_t generation;	/* bumped on every write of the file */
};

struct model {
	struct gud_display_mode modes[MODES_MAX];
	unsigned nmodes;
	uint8_t formats[GUD_FORMATS_MAX];
	unsigned nformats;
	bool lz4, status_on_set;
	uint32_t max_buffer;
};

/* A SET_BUFFER accepted, waiting for its bulk OUT. */
struct pending {
	bool set;
	struct gud_set_buffer buf;
};

struct emu {
	struct model model;
	int ep0, bulk, file;
	pthread_mutex_t lock;
	pthread_cond_t wake;
	struct fb_header hdr;
	uint8_t *pixels;	/* height * stride */
	uint8_t status;		/* of the last SET */
	bool plugged;		/* the function is enabled */
	unsigned plugs;		/* times it was disabled: a transfer from before is void */
	bool checked;		/* a STATE_CHECK passed since the last commit */
	struct gud_state state; /* the one checked */
	struct pending pending;
};

/* Bytes a pixel takes in the file (the sub-byte formats: one). */
static uint32_t file_bpp(uint8_t format)
{
	unsigned bits = gud_format_bits(format);

	return bits < 8 ? 1 : bits / 8;
}

/* Events on stdout, one a line, for the scripts that wait for them. */
static void say(const char *what)
{
	printf("%s\n", what);
	fflush(stdout);
}

/* ---- the framebuffer file ---- */

static int write_file(struct emu *e, uint32_t row0, uint32_t rows)
{
	struct fb_header *h = &e->hdr;
	size_t len = (size_t)rows * h->stride;

	h->generation++;
	if (len && pwrite(e->file, e->pixels + (size_t)row0 * h->stride, len,
			  GUDEMU_HEADER_SIZE + (off_t)row0 * h->stride) != (ssize_t)len)
		return -errno;
	if (pwrite(e->file, h, sizeof(*h), 0) != (ssize_t)sizeof(*h))
		return -errno;
	return fdatasync(e->file) < 0 && errno != EINVAL ? -errno : 0;
}

static void poison(struct emu *e)
{
	if (e->pixels)
		memset(e->pixels, GUDEMU_POISON, (size_t)e->hdr.height * e->hdr.stride);
}

static int commit_state(struct emu *e)
{
	const struct gud_state *s = &e->state;
	uint32_t w = s->mode.hdisplay, h = s->mode.vdisplay;
	uint32_t stride = w * file_bpp(s->format);
	uint8_t *px = malloc((size_t)stride * h);

	if (!px)
		return -ENOMEM;
	free(e->pixels);
	e->pixels = px;
	e->hdr.width = w;
	e->hdr.height = h;
	e->hdr.stride = stride;
	e->hdr.format = s->format;
	e->hdr.commits++;
	poison(e);
	return write_file(e, 0, h);
}

/* ---- decoding a buffer ---- */

static void put_rows(struct emu *e, const struct gud_set_buffer *b, const uint8_t *src)
{
	uint8_t fmt = (uint8_t)e->hdr.format;
	uint32_t bpp = file_bpp(fmt);
	size_t pitch = gud_format_pitch(fmt, b->width);

	for (uint32_t y = 0; y < b->height; y++) {
		const uint8_t *row = src + y * pitch;
		uint8_t *dst = e->pixels + (size_t)(b->y + y) * e->hdr.stride + (size_t)b->x * bpp;

		if (fmt == GUD_FORMAT_R1) {
			for (uint32_t x = 0; x < b->width; x++)
				dst[x] = row[x / 8] & (0x80u >> (x % 8)) ? 255 : 0;
		} else if (fmt == GUD_FORMAT_XRGB1111) {
			for (uint32_t x = 0; x < b->width; x++)
				dst[x] = x % 2 ? row[x / 2] & 15 : row[x / 2] >> 4;
		} else {
			memcpy(dst, row, pitch);
		}
	}
}

/* data holds the wire bytes of b (got of them arrived); 0 once drawn. */
static int decode(struct emu *e, const struct gud_set_buffer *b, const uint8_t *data, size_t got,
		  uint8_t *scratch)
{
	const uint8_t *src = data;

	if (b->compression) {
		int n = LZ4_decompress_safe((const char *)data, (char *)scratch, (int)got,
					    (int)b->length);

		if (got != b->compressed_length || n < 0 || (uint32_t)n != b->length)
			return -EBADMSG;
		src = scratch;
	} else if (got != b->length) {
		return -EBADMSG;
	}
	put_rows(e, b, src);
	e->hdr.buffers++;
	e->hdr.lz4_buffers += b->compression != 0;
	e->hdr.pixels += (uint64_t)b->width * b->height;
	e->hdr.wire_bytes += got;
	printf("buffer %u,%u %ux%u %zu bytes%s\n", b->x, b->y, b->width, b->height, got,
	       b->compression ? " lz4" : "");
	fflush(stdout);
	return write_file(e, b->y, b->height);
}

/* Read exactly len bytes of one bulk transfer; fewer when it ends short. */
static ssize_t read_bulk(int fd, uint8_t *dst, size_t len)
{
	size_t got = 0;

	while (got < len) {
		size_t want = len - got < CHUNK ? len - got : CHUNK;
		ssize_t n = read(fd, dst + got, want);

		if (n < 0)
			return -errno;
		got += (size_t)n;
		if ((size_t)n < want)
			break;
	}
	return (ssize_t)got;
}

/* The bulk thread: each accepted SET_BUFFER's transfer, then decoding it. */
static void *bulk_loop(void *arg)
{
	struct emu *e = arg;
	size_t cap = 0;
	uint8_t *data = NULL, *scratch = NULL;

	for (;;) {
		pthread_mutex_lock(&e->lock);
		while (!e->pending.set)
			pthread_cond_wait(&e->wake, &e->lock);
		/* Taken: the next SET_BUFFER may come as soon as this transfer ends. */
		struct gud_set_buffer b = e->pending.buf;
		unsigned plug = e->plugs;

		e->pending.set = false;
		pthread_mutex_unlock(&e->lock);

		size_t len = b.compression ? b.compressed_length : b.length;

		if (len > cap || b.length > cap) {
			size_t want = len > b.length ? len : b.length;

			free(data);
			free(scratch);
			data = malloc(want);
			scratch = malloc(want);
			cap = data && scratch ? want : 0;
		}
		ssize_t got = cap ? read_bulk(e->bulk, data, len) : -ENOMEM;

		pthread_mutex_lock(&e->lock);
		/* Unplugged meanwhile: the transfer is gone, and it is no bad data. */
		if (plug == e->plugs) {
			if (got >= 0 && decode(e, &b, data, (size_t)got, scratch) < 0) {
				e->hdr.bad_data++;
				write_file(e, 0, 0);
			}
		}
		pthread_mutex_unlock(&e->lock);
	}
	return NULL;
}

/* ---- control requests ---- */

static bool offers_format(const struct model *m, uint8_t format)
{
	for (unsigned i = 0; i < m->nformats; i++)
		if (m->formats[i] == format)
			return true;
	return false;
}

static uint8_t check_state(struct emu *e, const uint8_t *data, size_t len)
{
	const struct model *m = &e->model;
	struct gud_state s;

	if (len != sizeof(s)) /* no properties are offered */
		return GUD_STATUS_INVALID_PARAMETER;
	memcpy(&s, data, sizeof(s));
	if (!offers_format(m, s.format) || s.connector != 0)
		return GUD_STATUS_INVALID_PARAMETER;
	for (unsigned i = 0; i < m->nmodes; i++) {
		struct gud_display_mode mode = m->modes[i];

		mode.flags = s.mode.flags; /* the preferred flag may come back or not */
		if (!memcmp(&mode, &s.mode, sizeof(mode))) {
			e->state = s;
			e->checked = true;
			return GUD_STATUS_OK;
		}
	}
	return GUD_STATUS_INVALID_PARAMETER;
}

static uint8_t check_buffer(const struct emu *e, const struct gud_set_buffer *b)
{
	const struct fb_header *h = &e->hdr;
	uint64_t len = (uint64_t)gud_format_pitch((uint8_t)h->format, b->width) * b->height;
	uint64_t sent = b->compression ? b->compressed_length : b->length;

	if (!h->format)
		return GUD_STATUS_PROTOCOL_ERROR;
	if (!b->width || !b->height || (uint64_t)b->x + b->width > h->width ||
	    (uint64_t)b->y + b->height > h->height || b->length != len)
		return GUD_STATUS_INVALID_PARAMETER;
	if (b->compression & ~(uint8_t)(e->model.lz4 ? GUD_COMPRESSION_LZ4 : 0))
		return GUD_STATUS_INVALID_PARAMETER;
	if (!sent || (e->model.max_buffer && sent > e->model.max_buffer))
		return GUD_STATUS_INVALID_PARAMETER;
	if (b->compression && b->compressed_length > (uint32_t)LZ4_compressBound((int)b->length))
		return GUD_STATUS_INVALID_PARAMETER;
	return GUD_STATUS_OK;
}

static uint8_t set_buffer(struct emu *e, const uint8_t *data)
{
	struct gud_set_buffer b;
	uint8_t st;

	memcpy(&b, data, sizeof(b));
	st = check_buffer(e, &b);
	if (st == GUD_STATUS_OK) {
		e->pending.buf = b;
		e->pending.set = true;
		pthread_cond_signal(&e->wake);
	}
	return st;
}

/* A SET request's data: the status it leaves. */
static uint8_t handle_set(struct emu *e, uint8_t req, const uint8_t *data, size_t len)
{
	switch (req) {
	case GUD_REQ_SET_BUFFER:
		return set_buffer(e, data);
	case GUD_REQ_SET_STATE_CHECK:
		return check_state(e, data, len);
	case GUD_REQ_SET_STATE_COMMIT:
		if (!e->checked)
			return GUD_STATUS_PROTOCOL_ERROR;
		e->checked = false;
		return commit_state(e) ? GUD_STATUS_ERROR : GUD_STATUS_OK;
	case GUD_REQ_SET_CONTROLLER_ENABLE:
		return data[0] > 1 ? GUD_STATUS_INVALID_PARAMETER : GUD_STATUS_OK;
	case GUD_REQ_SET_DISPLAY_ENABLE:
		if (data[0] > 1)
			return GUD_STATUS_INVALID_PARAMETER;
		e->hdr.enabled = data[0];
		write_file(e, 0, 0);
		say(data[0] ? "display on" : "display off");
		return GUD_STATUS_OK;
	}
	return GUD_STATUS_REQUEST_NOT_SUPPORTED;
}

#define LEN_ANY (-1)	 /* any wLength the buffer holds */
#define LEN_UNKNOWN (-2) /* no such SET request */

/* The wLength a SET request must have. */
static int set_length(uint8_t req)
{
	switch (req) {
	case GUD_REQ_SET_BUFFER:
		return (int)sizeof(struct gud_set_buffer);
	case GUD_REQ_SET_STATE_CHECK:
		return LEN_ANY;
	case GUD_REQ_SET_STATE_COMMIT:
		return 0;
	case GUD_REQ_SET_CONTROLLER_ENABLE:
	case GUD_REQ_SET_DISPLAY_ENABLE:
		return 1;
	}
	return LEN_UNKNOWN;
}

static void stall(struct emu *e, bool in)
{
	/* FunctionFS stalls a pending setup on I/O in the wrong direction. */
	if (in) {
		if (read(e->ep0, NULL, 0) >= 0 || errno != EL2HLT)
			fprintf(stderr, "gudemu: stall: %s\n", strerror(errno));
	} else if (write(e->ep0, NULL, 0) >= 0 || errno != EL2HLT) {
		fprintf(stderr, "gudemu: stall: %s\n", strerror(errno));
	}
}

static void reply(struct emu *e, const void *data, size_t len, uint16_t wlength)
{
	if (write(e->ep0, data, len < wlength ? len : wlength) < 0)
		fprintf(stderr, "gudemu: ep0 write: %s\n", strerror(errno));
}

static void handle_get(struct emu *e, const struct usb_ctrlrequest *c)
{
	const struct model *m = &e->model;
	uint16_t wlength = c->wLength, connector = c->wValue;
	uint8_t buf[MODES_MAX * sizeof(struct gud_display_mode)];
	size_t len = 0;

	switch (c->bRequest) {
	case GUD_REQ_GET_STATUS:
		buf[len++] = e->status;
		break;
	case GUD_REQ_GET_DESCRIPTOR: {
		struct gud_display_descriptor d = {
			.magic = GUD_DISPLAY_MAGIC,
			.version = GUD_DISPLAY_VERSION,
			.flags = m->status_on_set ? GUD_DISPLAY_FLAG_STATUS_ON_SET : 0,
			.compression = m->lz4 ? GUD_COMPRESSION_LZ4 : 0,
			.max_buffer_size = m->max_buffer,
			.min_width = UINT32_MAX,
			.min_height = UINT32_MAX,
		};
		for (unsigned i = 0; i < m->nmodes; i++) {
			uint32_t w = m->modes[i].hdisplay, h = m->modes[i].vdisplay;

			d.min_width = w < d.min_width ? w : d.min_width;
			d.max_width = w > d.max_width ? w : d.max_width;
			d.min_height = h < d.min_height ? h : d.min_height;
			d.max_height = h > d.max_height ? h : d.max_height;
		}
		memcpy(buf, &d, sizeof(d));
		len = sizeof(d);
		break;
	}
	case GUD_REQ_GET_FORMATS:
		memcpy(buf, m->formats, m->nformats);
		len = m->nformats;
		break;
	case GUD_REQ_GET_PROPERTIES:
		break;
	case GUD_REQ_GET_CONNECTORS: {
		struct gud_connector conn = {.type = GUD_CONNECTOR_PANEL, .flags = 0};

		memcpy(buf, &conn, sizeof(conn));
		len = sizeof(conn);
		break;
	}
	case GUD_REQ_GET_CONNECTOR_PROPERTIES:
	case GUD_REQ_GET_CONNECTOR_EDID:
		if (connector)
			goto bad;
		break;
	case GUD_REQ_GET_CONNECTOR_STATUS:
		if (connector)
			goto bad;
		buf[len++] = GUD_CONNECTOR_STATUS_CONNECTED;
		break;
	case GUD_REQ_GET_CONNECTOR_MODES:
		if (connector)
			goto bad;
		len = m->nmodes * sizeof(m->modes[0]);
		memcpy(buf, m->modes, len);
		break;
	default:
		e->status = GUD_STATUS_REQUEST_NOT_SUPPORTED;
		stall(e, true);
		return;
	}
	if (c->bRequest != GUD_REQ_GET_STATUS)
		e->status = GUD_STATUS_OK;
	reply(e, buf, len, wlength);
	return;
bad:
	e->status = GUD_STATUS_INVALID_PARAMETER;
	stall(e, true);
}

static void handle_setup(struct emu *e, const struct usb_ctrlrequest *c)
{
	uint16_t wlength = c->wLength;
	uint8_t data[sizeof(struct gud_state) + GUD_PROPERTIES_MAX * sizeof(struct gud_property)];
	int want = set_length(c->bRequest);
	ssize_t n = 0;

	if ((c->bRequestType & USB_TYPE_MASK) != USB_TYPE_VENDOR) {
		stall(e, c->bRequestType & USB_DIR_IN);
		return;
	}
	if (c->bRequestType & USB_DIR_IN) {
		handle_get(e, c);
		return;
	}
	if (want == LEN_UNKNOWN || (want >= 0 && wlength != want) || wlength > sizeof(data)) {
		e->status = want == LEN_UNKNOWN ? GUD_STATUS_REQUEST_NOT_SUPPORTED
						: GUD_STATUS_PROTOCOL_ERROR;
		e->hdr.rejected++;
		stall(e, false);
		return;
	}
	n = read(e->ep0, wlength ? data : NULL, wlength);
	if (n != wlength) {
		fprintf(stderr, "gudemu: ep0 read: %s\n", n < 0 ? strerror(errno) : "short");
		return;
	}
	e->status = handle_set(e, c->bRequest, data, wlength);
	if (e->status != GUD_STATUS_OK) {
		e->hdr.rejected++;
		write_file(e, 0, 0);
	}
}

/* Unplugged: the picture goes, and so does a transfer waited for. */
static void disable(struct emu *e)
{
	e->plugged = false;
	e->plugs++;
	e->pending.set = false;
	e->checked = false;
	e->hdr.enabled = 0;
	poison(e);
	write_file(e, 0, e->hdr.height);
}

static int serve(struct emu *e)
{
	struct usb_functionfs_event ev[4];

	for (;;) {
		ssize_t n = read(e->ep0, ev, sizeof(ev));

		if (n < 0 && errno == EINTR)
			continue;
		if (n < 0)
			return -errno;
		pthread_mutex_lock(&e->lock);
		for (size_t i = 0; i < (size_t)n / sizeof(ev[0]); i++) {
			switch (ev[i].type) {
			case FUNCTIONFS_SETUP:
				handle_setup(e, &ev[i].u.setup);
				break;
			case FUNCTIONFS_ENABLE:
				e->hdr.connects++;
				e->plugged = true;
				write_file(e, 0, 0);
				say("enabled");
				break;
			/* An unbind may come without the disable (FunctionFS drops it). */
			case FUNCTIONFS_DISABLE:
			case FUNCTIONFS_UNBIND:
				if (e->plugged) {
					disable(e);
					say("disabled");
				}
				break;
			}
		}
		pthread_mutex_unlock(&e->lock);
	}
}

/* ---- start-up ---- */

/* One interface (vendor class) with one bulk OUT endpoint, at each speed. */
#define FUNCTION_DESCS(maxpacket)                                                                  \
	{                                                                                          \
		.intf = {.bLength = USB_DT_INTERFACE_SIZE,                                         \
			 .bDescriptorType = USB_DT_INTERFACE,                                      \
			 .bNumEndpoints = 1,                                                       \
			 .bInterfaceClass = USB_CLASS_VENDOR_SPEC,                                 \
			 .iInterface = 1},                                                         \
		.out = {.bLength = USB_DT_ENDPOINT_SIZE,                                           \
			.bDescriptorType = USB_DT_ENDPOINT,                                        \
			.bEndpointAddress = 1 | USB_DIR_OUT,                                       \
			.bmAttributes = USB_ENDPOINT_XFER_BULK,                                    \
			.wMaxPacketSize = maxpacket},                                              \
	}

static const struct {
	struct usb_functionfs_descs_head_v2 head;
	uint32_t fs_count, hs_count;
	struct {
		struct usb_interface_descriptor intf;
		struct usb_endpoint_descriptor_no_audio out;
	} __attribute__((packed)) fs, hs;
} __attribute__((packed)) descriptors = {
	.head =
		{
			.magic = FUNCTIONFS_DESCRIPTORS_MAGIC_V2,
			.length = sizeof(descriptors),
			.flags = FUNCTIONFS_HAS_FS_DESC | FUNCTIONFS_HAS_HS_DESC,
		},
	.fs_count = 2,
	.hs_count = 2,
	.fs = FUNCTION_DESCS(64),
	.hs = FUNCTION_DESCS(512),
};
#undef FUNCTION_DESCS

#define INTERFACE_NAME "GUD display"
static const struct {
	struct usb_functionfs_strings_head head;
	struct {
		uint16_t code;
		char str[sizeof(INTERFACE_NAME)];
	} __attribute__((packed)) lang;
} __attribute__((packed)) strings = {
	.head =
		{
			.magic = FUNCTIONFS_STRINGS_MAGIC,
			.length = sizeof(strings),
			.str_count = 1,
			.lang_count = 1,
		},
	.lang = {0x0409, INTERFACE_NAME},
};

static int add_mode(struct model *m, const char *arg)
{
	unsigned w, h;
	char end;

	if (m->nmodes == MODES_MAX || sscanf(arg, "%ux%u%c", &w, &h, &end) != 2 || !w || !h ||
	    w > 4096 || h > 4096)
		return -EINVAL;
	m->modes[m->nmodes] = (struct gud_display_mode){
		.clock = (w + 48) * (h + 9) * 60 / 1000,
		.hdisplay = (uint16_t)w,
		.hsync_start = (uint16_t)(w + 16),
		.hsync_end = (uint16_t)(w + 32),
		.htotal = (uint16_t)(w + 48),
		.vdisplay = (uint16_t)h,
		.vsync_start = (uint16_t)(h + 3),
		.vsync_end = (uint16_t)(h + 6),
		.vtotal = (uint16_t)(h + 9),
		.flags = m->nmodes == 0 ? GUD_MODE_FLAG_PREFERRED : 0u,
	};
	m->nmodes++;
	return 0;
}

static int set_formats(struct model *m, char *list)
{
	m->nformats = 0;
	for (char *name = strtok(list, ","); name; name = strtok(NULL, ",")) {
		uint8_t f = gud_format_parse(name);

		if (!f || m->nformats == GUD_FORMATS_MAX)
			return -EINVAL;
		m->formats[m->nformats++] = f;
	}
	return m->nformats ? 0 : -EINVAL;
}

static int parse(struct model *m, int argc, char **argv, int *next)
{
	int i = 1;

	for (; i < argc && argv[i][0] == '-'; i++) {
		const char *opt = argv[i];
		char *val = i + 1 < argc ? argv[i + 1] : NULL;
		char *end;

		if (!strcmp(opt, "--lz4")) {
			m->lz4 = true;
		} else if (!strcmp(opt, "--status-on-set")) {
			m->status_on_set = true;
		} else if (!val) {
			return -EINVAL;
		} else if (!strcmp(opt, "--mode") && add_mode(m, val) == 0) {
			i++;
		} else if (!strcmp(opt, "--formats") && set_formats(m, val) == 0) {
			i++;
		} else if (!strcmp(opt, "--max-buffer")) {
			unsigned long v = strtoul(val, &end, 10);

			if (*end || !*val || v > UINT32_MAX)
				return -EINVAL;
			m->max_buffer = (uint32_t)v;
			i++;
		} else {
			return -EINVAL;
		}
	}
	if (!m->nmodes)
		add_mode(m, "640x480");
	if (!m->nformats)
		m->formats[m->nformats++] = GUD_FORMAT_XRGB8888;
	*next = i;
	return argc - i == 2 ? 0 : -EINVAL;
}

static int open_ffs(struct emu *e, const char *dir)
{
	char path[4096];

	snprintf(path, sizeof(path), "%s/ep0", dir);
	e->ep0 = open(path, O_RDWR);
	if (e->ep0 < 0)
		return -errno;
	if (write(e->ep0, &descriptors, sizeof(descriptors)) != sizeof(descriptors) ||
	    write(e->ep0, &strings, sizeof(strings)) != sizeof(strings))
		return -errno;
	snprintf(path, sizeof(path), "%s/ep1", dir);
	e->bulk = open(path, O_RDWR);
	return e->bulk < 0 ? -errno : 0;
}

int main(int argc, char **argv)
{
	static struct emu e = {
		.lock = PTHREAD_MUTEX_INITIALIZER,
		.wake = PTHREAD_COND_INITIALIZER,
		.hdr = {.magic = GUDEMU_MAGIC, .header_size = GUDEMU_HEADER_SIZE},
	};
	pthread_t bulk;
	int next, ret;

	if (parse(&e.model, argc, argv, &next)) {
		fprintf(stderr, "usage: gudemu [--mode WxH]... [--formats NAME,...] [--lz4] "
				"[--max-buffer BYTES] [--status-on-set] FFS_DIR FILE\n");
		return 2;
	}
	e.file = open(argv[next + 1], O_RDWR | O_CREAT, 0644);
	if (e.file < 0 || write_file(&e, 0, 0)) {
		perror(argv[next + 1]);
		return 1;
	}
	ret = open_ffs(&e, argv[next]);
	if (ret) {
		fprintf(stderr, "gudemu: %s: %s\n", argv[next], strerror(-ret));
		return 1;
	}
	ret = pthread_create(&bulk, NULL, bulk_loop, &e);
	if (ret) {
		fprintf(stderr, "gudemu: thread: %s\n", strerror(ret));
		return 1;
	}
	say("ready");
	ret = serve(&e);
	fprintf(stderr, "gudemu: ep0: %s\n", strerror(-ret));
	return 1;
}
