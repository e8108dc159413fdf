/* SPDX-License-Identifier: MIT */
/*
 * The output backend interface. One file per backend under daemon/backends/,
 * one entry each in the table in backend.c (the only place with #ifdef HAVE_*).
 *
 * The compositor owns a RAM shadow frame in XRGB8888 (opaque 0x00RRGGBB,
 * stride in pixels). On present, a backend converts the damaged rectangles of
 * the shadow into its scanout format, writing them into the buffer it will
 * show next — plus whatever damage that buffer missed since it was last
 * shown (see damage.h) — and never reads scanout memory: backend_upload()
 * does that for every backend. Then it flips. The frame handed to present
 * may also be an opaque layer's surface, whose X byte is 0xff: it is read
 * only through convert_rect(), which ignores the X byte.
 */
#ifndef BACKEND_H
#define BACKEND_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "damage.h"

struct backend;

struct backend_desc {
	uint32_t width, height;
	uint32_t format;	/* enum proto_format of the scanout */
};

/* How a backend tells the daemon a frame reached the screen. */
struct backend_listener {
	void (*presented)(void *data, uint64_t output_frame, uint64_t time_ns);
	void *data;
};

struct backend_impl {
	const char *name;
	const char *usage;	/* e.g. "mem[:WxH[:FORMAT]][,file=PATH]" for --help */
	/*
	 * args: backend_args() of the spec (NULL when none). Logs the reason and
	 * returns NULL on failure.
	 */
	struct backend *(*create)(const char *args, const struct backend_listener *l);
	void (*destroy)(struct backend *b);	/* NULL-safe; restores the display */
	void (*describe)(const struct backend *b, struct backend_desc *out);
	/* fd to poll for readability (flip events, master changes), or -1. */
	int (*fd)(const struct backend *b);
	/*
	 * Show the frame; damage lists the rectangles that changed since the
	 * previous present (non-overlapping, inside the frame).
	 * 0 when the flip was queued or done (the listener is called when it
	 * is on screen, possibly before return), -EBUSY while a flip is
	 * still pending or the display is not ours, other -errno on failure.
	 */
	int (*present)(struct backend *b, const uint32_t *frame, int32_t stride,
		       const struct damage *damage);
	/* The fd was readable: 0 or -errno. */
	int (*dispatch)(struct backend *b);
	/*
	 * Display power (DPMS on DRM, FBIOBLANK on fbdev, the device's display
	 * enable on USB): blank true turns the display off, false on again.
	 * Presents go on while blanked and are shown once it is on. NULL when
	 * the backend cannot blank. 0 or -errno, logged.
	 */
	int (*blank)(struct backend *b, bool blank);
	/*
	 * The display's own backlight, 0 .. 100 (a USB display's brightness
	 * property); NULL when it has none. 0 or -errno, logged.
	 */
	int (*set_brightness)(struct backend *b, unsigned percent);
};

/* One scanout buffer as a present writes it (never reads it). */
struct backend_target {
	uint8_t *pixels;
	size_t stride;	 /* bytes per row */
	uint32_t format; /* enum proto_format */
	bool dither;	 /* ordered dithering for 16-bit formats */
};

/*
 * The upload of a present into scanout buffer i of those ages tracks: the
 * rectangles it needs (damage plus what it missed since it was last
 * written, see damage_ages_take()) converted from frame (XRGB8888, stride
 * in pixels) into t. Returns the bytes written.
 */
uint64_t backend_upload(struct damage_ages *ages, unsigned i, const struct damage *damage,
			const uint32_t *frame, int32_t stride, const struct backend_target *t);

/*
 * A backend spec is "name", "name:args" or "name,options" (the same as
 * "name:,options"). Find a backend by the name in spec; NULL when unknown
 * or not built.
 */
const struct backend_impl *backend_find(const char *spec);

/* The args of spec for the backend's create: after ':', from ',' on, or NULL when none. */
const char *backend_args(const char *spec);

/* The built-in backends, NULL-terminated, for --help. */
extern const struct backend_impl *const backend_table[];

/*
 * The names of the backends built in, separated by one blank ("mem drm
 * fbdev gud"), into out (cap bytes, NUL-terminated, cut if need be): the
 * length they need, NUL not counted.
 */
size_t backend_names(char *out, size_t cap);

#endif
