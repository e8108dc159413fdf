/* SPDX-License-Identifier: MIT */
/*
 * The GUD (Generic USB Display) protocol as it travels: vendor control
 * requests on the display's interface, then bulk OUT transfers of pixels.
 * Shared by the gud backend (the host) and the project's device emulators,
 * so that both read one definition. Every structure is packed and
 * little-endian, as on the wire (proto.h asserts a little-endian host).
 *
 * A host probes DESCRIPTOR, FORMATS, PROPERTIES, CONNECTORS and each
 * connector's STATUS and MODES; enables the display with STATE_CHECK,
 * CONTROLLER_ENABLE(1), STATE_COMMIT, DISPLAY_ENABLE(1); then flushes:
 * SET_BUFFER naming a rectangle, then one bulk OUT of that rectangle's
 * pixels, tightly packed (pitch = width * bytes per pixel) or, with
 * compression GUD_COMPRESSION_LZ4, as one LZ4 raw block of them.
 */
#ifndef GUD_WIRE_H
#define GUD_WIRE_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* Where to find a GUD device. */
#define GUD_VID_LINUX_GADGET	0x1d50u
#define GUD_PID_LINUX_GADGET	0x614du
#define GUD_VID_PICO		0x16d0u
#define GUD_PID_PICO		0x10a9u
#define GUD_INTERFACE_CLASS	0xffu	/* vendor specific, subclass and protocol 0 */

/* Control transfers: vendor type, interface recipient; wIndex the interface, wValue the connector. */
#define GUD_REQTYPE_IN		0xc1u
#define GUD_REQTYPE_OUT		0x41u
#define GUD_CONTROL_TIMEOUT_MS	5000u
#define GUD_BULK_TIMEOUT_MS	3000u

enum gud_request {
	GUD_REQ_GET_STATUS = 0x00,		/* IN u8, enum gud_status */
	GUD_REQ_GET_DESCRIPTOR = 0x01,		/* IN struct gud_display_descriptor */
	GUD_REQ_GET_FORMATS = 0x40,		/* IN up to GUD_FORMATS_MAX u8 */
	GUD_REQ_GET_PROPERTIES = 0x41,		/* IN up to GUD_PROPERTIES_MAX gud_property */
	GUD_REQ_GET_CONNECTORS = 0x50,		/* IN up to GUD_CONNECTORS_MAX gud_connector */
	GUD_REQ_GET_CONNECTOR_PROPERTIES = 0x51,
	GUD_REQ_GET_CONNECTOR_STATUS = 0x54,	/* IN u8, GUD_CONNECTOR_STATUS_* */
	GUD_REQ_GET_CONNECTOR_MODES = 0x55,	/* IN up to GUD_MODES_MAX gud_display_mode */
	GUD_REQ_GET_CONNECTOR_EDID = 0x56,	/* IN up to 2048 bytes */
	GUD_REQ_SET_BUFFER = 0x60,		/* OUT struct gud_set_buffer */
	GUD_REQ_SET_STATE_CHECK = 0x61,		/* OUT struct gud_state, then properties */
	GUD_REQ_SET_STATE_COMMIT = 0x62,	/* OUT, no data */
	GUD_REQ_SET_CONTROLLER_ENABLE = 0x63,	/* OUT u8 0 or 1 */
	GUD_REQ_SET_DISPLAY_ENABLE = 0x64,	/* OUT u8 0 or 1 */
};

enum gud_status {
	GUD_STATUS_OK = 0,
	GUD_STATUS_BUSY = 1,
	GUD_STATUS_REQUEST_NOT_SUPPORTED = 2,
	GUD_STATUS_PROTOCOL_ERROR = 3,
	GUD_STATUS_INVALID_PARAMETER = 4,
	GUD_STATUS_ERROR = 5,
};

#define GUD_FORMATS_MAX		32u
#define GUD_PROPERTIES_MAX	32u
#define GUD_CONNECTORS_MAX	32u
#define GUD_MODES_MAX		128u
#define GUD_EDID_MAX		2048u

#define GUD_DISPLAY_MAGIC		0x1d50614du
#define GUD_DISPLAY_VERSION		1u
#define GUD_DISPLAY_FLAG_STATUS_ON_SET	(1u << 0)	/* ask GET_STATUS after every SET */
#define GUD_DISPLAY_FLAG_FULL_UPDATE	(1u << 1)	/* every flush is the whole frame */
#define GUD_COMPRESSION_LZ4		(1u << 0)

struct gud_display_descriptor {
	uint32_t magic;
	uint8_t version;
	uint32_t flags;
	uint8_t compression;		/* GUD_COMPRESSION_* the device takes */
	uint32_t max_buffer_size;	/* bytes one flush may carry, 0: no limit */
	uint32_t min_width, max_width;
	uint32_t min_height, max_height;
} __attribute__((packed));
_Static_assert(sizeof(struct gud_display_descriptor) == 30, "GUD descriptor layout");

/* Pixel formats (GET_FORMATS, gud_state.format); byte orders as DRM's little-endian fourccs. */
enum gud_format {
	GUD_FORMAT_R1 = 0x01,		/* 1 bit a pixel, MSB first, rows padded to a byte */
	GUD_FORMAT_R8 = 0x08,		/* grey */
	GUD_FORMAT_XRGB1111 = 0x20,	/* 4 bits (X R G B), two a byte, the leftmost in the high nibble */
	GUD_FORMAT_RGB332 = 0x30,	/* R in bits 7-5, G 4-2, B 1-0 */
	GUD_FORMAT_RGB565 = 0x40,
	GUD_FORMAT_RGB888 = 0x50,
	GUD_FORMAT_XRGB8888 = 0x80,
	GUD_FORMAT_ARGB8888 = 0x81,
};

/* Bits a pixel of format; 0 when it is no GUD format. */
static inline unsigned gud_format_bits(uint8_t format)
{
	switch (format) {
	case GUD_FORMAT_R1: return 1;
	case GUD_FORMAT_XRGB1111: return 4;
	case GUD_FORMAT_R8: case GUD_FORMAT_RGB332: return 8;
	case GUD_FORMAT_RGB565: return 16;
	case GUD_FORMAT_RGB888: return 24;
	case GUD_FORMAT_XRGB8888: case GUD_FORMAT_ARGB8888: return 32;
	}
	return 0;
}

/* Bytes of a row of width pixels, tightly packed (the sub-byte formats padded to a byte). */
static inline size_t gud_format_pitch(uint8_t format, uint32_t width)
{
	return ((size_t)width * gud_format_bits(format) + 7) / 8;
}

/* Pixels a byte for the sub-byte formats (8, 2), else 1: where their rows start. */
static inline unsigned gud_format_block(uint8_t format)
{
	unsigned bits = gud_format_bits(format);

	return bits && bits < 8 ? 8 / bits : 1;
}

#define GUD_FORMAT_NAMES "r1, r8, xrgb1111, rgb332, rgb565, rgb888, xrgb8888, argb8888"

/* "r1", "xrgb8888" ...: the name of format, or NULL. */
static inline const char *gud_format_name(uint8_t format)
{
	switch (format) {
	case GUD_FORMAT_R1: return "r1";
	case GUD_FORMAT_R8: return "r8";
	case GUD_FORMAT_XRGB1111: return "xrgb1111";
	case GUD_FORMAT_RGB332: return "rgb332";
	case GUD_FORMAT_RGB565: return "rgb565";
	case GUD_FORMAT_RGB888: return "rgb888";
	case GUD_FORMAT_XRGB8888: return "xrgb8888";
	case GUD_FORMAT_ARGB8888: return "argb8888";
	}
	return NULL;
}

/* The format of a name, or 0. */
static inline uint8_t gud_format_parse(const char *name)
{
	for (unsigned f = 1; f < 256; f++) {
		const char *n = gud_format_name((uint8_t)f);

		if (n && strcmp(n, name) == 0)
			return (uint8_t)f;
	}
	return 0;
}

/* Properties: of the display (GET_PROPERTIES) or a connector; also sent in SET_STATE_CHECK. */
#define GUD_PROPERTY_BACKLIGHT_BRIGHTNESS	12u	/* 0 .. 100 */
#define GUD_PROPERTY_ROTATION			50u	/* bit mask */
struct gud_property {
	uint16_t prop;
	uint64_t val;
} __attribute__((packed));
_Static_assert(sizeof(struct gud_property) == 10, "GUD property layout");

enum gud_connector_type {
	GUD_CONNECTOR_PANEL = 0,
	GUD_CONNECTOR_VGA, GUD_CONNECTOR_COMPOSITE, GUD_CONNECTOR_SVIDEO,
	GUD_CONNECTOR_COMPONENT, GUD_CONNECTOR_DVI, GUD_CONNECTOR_DISPLAYPORT,
	GUD_CONNECTOR_HDMI,
};
struct gud_connector {
	uint8_t type;		/* enum gud_connector_type */
	uint32_t flags;
} __attribute__((packed));
_Static_assert(sizeof(struct gud_connector) == 5, "GUD connector layout");

#define GUD_CONNECTOR_STATUS_DISCONNECTED	0x00u
#define GUD_CONNECTOR_STATUS_CONNECTED		0x01u
#define GUD_CONNECTOR_STATUS_UNKNOWN		0x02u
#define GUD_CONNECTOR_STATUS_MASK		0x03u
#define GUD_CONNECTOR_STATUS_CHANGED		0x80u

#define GUD_MODE_FLAG_PREFERRED	(1u << 10)
struct gud_display_mode {
	uint32_t clock;		/* kHz */
	uint16_t hdisplay, hsync_start, hsync_end, htotal;
	uint16_t vdisplay, vsync_start, vsync_end, vtotal;
	uint32_t flags;
} __attribute__((packed));
_Static_assert(sizeof(struct gud_display_mode) == 24, "GUD mode layout");

/* A flush's rectangle; length the uncompressed bytes, compressed_length what is sent when compressed. */
struct gud_set_buffer {
	uint32_t x, y, width, height;
	uint32_t length;
	uint8_t compression;	/* 0 or GUD_COMPRESSION_LZ4 */
	uint32_t compressed_length;
} __attribute__((packed));
_Static_assert(sizeof(struct gud_set_buffer) == 25, "GUD set_buffer layout");

/* SET_STATE_CHECK's data: this, then 0 or more struct gud_property. */
struct gud_state {
	struct gud_display_mode mode;
	uint8_t format;		/* enum gud_format */
	uint8_t connector;	/* index into GET_CONNECTORS */
} __attribute__((packed));
_Static_assert(sizeof(struct gud_state) == 26, "GUD state layout");

#endif
