/* SPDX-License-Identifier: MIT */
/*
 * The fbdev backend: a Linux framebuffer device.
 *
 * Arguments (spec.h): [/dev/fbN][,nopan][,nodither]; the default is /dev/fb0.
 * 16-bit formats are dithered (4x4 ordered) unless nodither is given.
 * The format comes from the mode's bitfields (fbdev_format.h). When the
 * virtual screen holds two pages (asking the driver for them if needed)
 * and panning to the second one reads back, frames are drawn into the
 * hidden page and shown by panning; otherwise the one page receives the
 * damage after a vertical-sync wait, when the driver has a working one.
 * Framebuffer memory is only written. Blanking is FBIOBLANK
 * (FB_BLANK_POWERDOWN, FB_BLANK_UNBLANK; undone on exit); frames go on
 * being written meanwhile, without the vertical-sync wait or a pan (DRM's
 * fbdev emulation would turn the display on to pan), the page last
 * written shown at the unblank. The console
 * is switched to graphics mode while the backend runs; the console mode
 * and the screen mode found at start are restored on exit.
 */
#include <errno.h>
#include <fcntl.h>
#include <linux/kd.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include "backend.h"
#include "clock.h"
#include "damage.h"
#include "log.h"
#include "backends.h"
#include "fbdev_format.h"
#include "proto.h"
#include "spec.h"

#define FBDEV_CONSOLE "/dev/tty0"
#define FBDEV_VSYNC_MAX_NS 100000000u /* 100 ms */

struct backend {
	struct backend_listener listener;
	struct backend_desc desc;
	struct fbdev_spec spec;
	int fd;
	struct fb_var_screeninfo saved_var, var;
	struct fb_fix_screeninfo fix;
	bool var_changed;
	int tty; /* the console, or -1 without one */
	int saved_kd_mode;
	uint8_t *map;
	size_t map_size;
	unsigned npages, front;
	bool vsync;
	bool blanked; /* FBIOBLANK powered the display down */
	uint64_t frame;
	struct damage_ages ages;
};

/* Graphics mode keeps the console from drawing text over our frames. */
static void console_take(struct backend *b)
{
	b->tty = open(FBDEV_CONSOLE, O_RDWR | O_CLOEXEC);
	if (b->tty < 0 || ioctl(b->tty, KDGETMODE, &b->saved_kd_mode) < 0 ||
	    ioctl(b->tty, KDSETMODE, KD_GRAPHICS) < 0) {
		log_info("fbdev backend: no console to switch to graphics mode");
		if (b->tty >= 0)
			close(b->tty);
		b->tty = -1;
	}
}

static void console_give_back(struct backend *b)
{
	if (b->tty < 0)
		return;
	if (ioctl(b->tty, KDSETMODE, b->saved_kd_mode) < 0)
		log_warn("fbdev backend: console mode not restored: %s", strerror(errno));
	close(b->tty);
}

static int read_mode(struct backend *b)
{
	if (ioctl(b->fd, FBIOGET_VSCREENINFO, &b->var) < 0 ||
	    ioctl(b->fd, FBIOGET_FSCREENINFO, &b->fix) < 0)
		return -errno;
	return 0;
}

static bool two_pages_fit(const struct backend *b)
{
	return b->var.yres_virtual >= 2 * b->var.yres && b->fix.ypanstep &&
	       b->fix.smem_len >= (uint64_t)b->fix.line_length * 2 * b->var.yres;
}

/* Ask for a virtual screen two pages high, unless it already is. */
static void grow_virtual(struct backend *b)
{
	struct fb_var_screeninfo v = b->var;

	if (b->var.yres_virtual >= 2 * b->var.yres)
		return;
	v.yres_virtual = 2 * v.yres;
	v.yoffset = 0;
	v.activate = FB_ACTIVATE_NOW;
	if (ioctl(b->fd, FBIOPUT_VSCREENINFO, &v) == 0)
		b->var_changed = true;
	read_mode(b);
}

static int pan_to(struct backend *b, unsigned page)
{
	struct fb_var_screeninfo v = b->var;

	v.xoffset = 0;
	v.yoffset = page * b->var.yres;
	if (ioctl(b->fd, FBIOPAN_DISPLAY, &v) < 0)
		return -errno;
	b->var.yoffset = v.yoffset;
	return 0;
}

/*
 * DRM's fbdev emulation on these drivers takes a pan and reports it back,
 * but keeps scanning out the first page (seen in QEMU screendumps, 6.12).
 */
static bool pan_ignored(const struct fb_fix_screeninfo *fix)
{
	static const char *const drivers[] = {"bochs", "cirrus"};

	for (size_t i = 0; i < sizeof(drivers) / sizeof(drivers[0]); i++) {
		if (strncmp(fix->id, drivers[i], strlen(drivers[i])) == 0)
			return true;
	}
	return false;
}

/* Panning works when the driver takes the second page and reports it back. */
static bool pan_works(struct backend *b)
{
	struct fb_var_screeninfo v;

	if (pan_ignored(&b->fix)) {
		log_info("fbdev backend: %.16s shows only the first page; not panning", b->fix.id);
		return false;
	}

	if (pan_to(b, 1) < 0 || ioctl(b->fd, FBIOGET_VSCREENINFO, &v) < 0)
		return false;
	bool moved = v.yoffset == b->var.yres;

	return pan_to(b, 0) == 0 && moved;
}

static void choose_paging(struct backend *b)
{
	uint32_t arg = 0;

	b->npages = 1;
	if (!b->spec.nopan) {
		grow_virtual(b);
		if (two_pages_fit(b) && pan_works(b))
			b->npages = 2;
	}
	if (b->var.yoffset != 0)
		pan_to(b, 0);
	if (b->npages == 2)
		return;
	/*
	 * A driver without vblank support refuses at once; one whose wait
	 * takes longer than a few frames at 30 Hz would slow every present.
	 */
	uint64_t t0 = clock_now_ns();

	b->vsync = ioctl(b->fd, FBIO_WAITFORVSYNC, &arg) == 0 && clock_now_ns() - t0 < FBDEV_VSYNC_MAX_NS;
}

static int map_pages(struct backend *b)
{
	b->map_size = (size_t)b->fix.line_length * b->var.yres * b->npages;
	if (b->map_size > b->fix.smem_len) {
		log_error("fbdev backend: %s has %u bytes, a page needs %zu", b->spec.device,
			  b->fix.smem_len, b->map_size);
		return -ENOSPC;
	}
	b->map = mmap(NULL, b->map_size, PROT_WRITE, MAP_SHARED, b->fd, 0);
	if (b->map == MAP_FAILED) {
		b->map = NULL;
		log_error("fbdev backend: mmap %s: %s", b->spec.device, strerror(errno));
		return -errno;
	}
	return 0;
}

static int open_device(struct backend *b)
{
	const char *why;
	int ret;

	b->fd = open(b->spec.device, O_RDWR | O_CLOEXEC);
	ret = b->fd < 0 ? -errno : read_mode(b);
	if (ret == -ENOTTY || ret == -EINVAL) {
		log_error("fbdev backend: %s is not a framebuffer device", b->spec.device);
		return -ENODEV;
	}
	if (ret < 0) {
		log_error("fbdev backend: %s: %s", b->spec.device, strerror(-ret));
		return ret;
	}
	b->saved_var = b->var;
	b->desc = (struct backend_desc){b->var.xres, b->var.yres,
					fbdev_format(&b->var, &b->fix, &why)};
	if (!b->desc.format) {
		log_error("fbdev backend: %s is %s (%u bpp, r%u:%u g%u:%u b%u:%u); "
			  "rasterd needs 16, 24 or 32-bit packed true colour",
			  b->spec.device, why, b->var.bits_per_pixel, b->var.red.offset,
			  b->var.red.length, b->var.green.offset, b->var.green.length,
			  b->var.blue.offset, b->var.blue.length);
		return -ENOTSUP;
	}
	return 0;
}

static void fbdev_destroy(struct backend *b)
{
	if (!b)
		return;
	if (b->map)
		munmap(b->map, b->map_size);
	if (b->fd >= 0 && b->blanked && ioctl(b->fd, FBIOBLANK, FB_BLANK_UNBLANK) < 0)
		log_warn("fbdev backend: display not unblanked: %s", strerror(errno));
	if (b->fd >= 0 && b->var_changed) {
		b->saved_var.activate = FB_ACTIVATE_NOW;
		if (ioctl(b->fd, FBIOPUT_VSCREENINFO, &b->saved_var) < 0)
			log_warn("fbdev backend: screen mode not restored: %s", strerror(errno));
	} else if (b->fd >= 0 && b->var.yoffset != b->saved_var.yoffset) {
		ioctl(b->fd, FBIOPAN_DISPLAY, &b->saved_var);
	}
	console_give_back(b);
	if (b->fd >= 0)
		close(b->fd);
	spec_finish_fbdev(&b->spec);
	free(b);
}

static struct backend *fbdev_create(const char *args, const struct backend_listener *l)
{
	struct backend *b = calloc(1, sizeof(*b));

	if (!b)
		return NULL;
	b->fd = b->tty = -1;
	b->listener = *l;
	if (spec_parse_fbdev(args, &b->spec) < 0 || open_device(b) < 0)
		goto fail;
	console_take(b);
	choose_paging(b);
	if (map_pages(b) < 0)
		goto fail;
	damage_ages_init(&b->ages, b->npages, b->desc.width, b->desc.height);
	log_info("fbdev backend: %s (%.16s) %ux%u %s, line %u bytes, %s%s", b->spec.device,
		 b->fix.id, b->desc.width, b->desc.height, proto_format_name(b->desc.format),
		 b->fix.line_length,
		 b->npages == 2 ? "two pages, panning" : "one page, damage copy",
		 b->vsync ? ", vsync" : "");
	return b;
fail:
	fbdev_destroy(b);
	return NULL;
}

static void fbdev_describe(const struct backend *b, struct backend_desc *out)
{
	*out = b->desc;
}

static int fbdev_fd(const struct backend *b)
{
	(void)b;
	return -1;
}

/* Before writing the only page: wait for the vertical blank, if it ever worked. */
static void wait_vsync(struct backend *b)
{
	uint32_t arg = 0;

	if (b->vsync && ioctl(b->fd, FBIO_WAITFORVSYNC, &arg) < 0) {
		log_warn("fbdev backend: vsync wait failed (%s); copying without it",
			 strerror(errno));
		b->vsync = false;
	}
}

static int fbdev_present(struct backend *b, const uint32_t *frame, int32_t stride,
			 const struct damage *damage)
{
	unsigned back = b->npages == 2 ? 1 - b->front : 0;
	struct backend_target page = {
		b->map + (size_t)back * b->var.yres * b->fix.line_length,
		b->fix.line_length,
		b->desc.format,
		b->spec.dither,
	};
	uint64_t bytes;
	int ret = 0;

	/* a blanked display has no vertical blank to wait for */
	if (b->npages == 1 && !b->blanked)
		wait_vsync(b);
	bytes = backend_upload(&b->ages, back, damage, frame, stride, &page);
	/* Drivers with deferred I/O show mmap writes on fsync, not at once. */
	fsync(b->fd);
	/* DRM's fbdev emulation turns a blanked display on again to pan: pan at the unblank */
	if (b->npages == 2 && !b->blanked)
		ret = pan_to(b, back);
	if (ret < 0) {
		log_warn("fbdev backend: pan: %s", strerror(-ret));
		damage_ages_invalidate(&b->ages);
		return ret;
	}
	b->front = back;
	b->frame++;
	log_debug("fbdev backend: frame %llu on screen (page %u, %llu bytes written)",
		  (unsigned long long)b->frame, back, (unsigned long long)bytes);
	b->listener.presented(b->listener.data, b->frame, clock_now_ns());
	return 0;
}

static int fbdev_dispatch(struct backend *b)
{
	(void)b;
	return 0;
}

/* FBIOBLANK: powered down, or on again; frames go on being written. */
static int fbdev_blank(struct backend *b, bool blank)
{
	if (ioctl(b->fd, FBIOBLANK, blank ? FB_BLANK_POWERDOWN : FB_BLANK_UNBLANK) < 0) {
		int err = errno;

		log_warn("fbdev backend: FBIOBLANK %s: %s", blank ? "powerdown" : "unblank",
			 strerror(err));
		return -err;
	}
	b->blanked = blank;
	/* show the page the frames presented while blanked went to */
	if (!blank && b->npages == 2 && b->var.yoffset != b->front * b->var.yres &&
	    pan_to(b, b->front) < 0)
		log_warn("fbdev backend: pan after unblanking: %s", strerror(errno));
	return 0;
}

const struct backend_impl backend_fbdev = {
	.name = "fbdev",
	.usage = "fbdev[:/dev/fbN][,nopan][,nodither]  Linux framebuffer (default /dev/fb0; "
		 "16-bit formats dithered)",
	.create = fbdev_create,
	.destroy = fbdev_destroy,
	.describe = fbdev_describe,
	.fd = fbdev_fd,
	.present = fbdev_present,
	.dispatch = fbdev_dispatch,
	.blank = fbdev_blank,
};
