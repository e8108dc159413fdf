/* SPDX-License-Identifier: MIT */
/*
 * The gud backend: a USB display speaking GUD (Generic USB Display), driven
 * from user space with libusb (the device itself: gud_device.h; what a
 * flush sends: gud_flush.h).
 *
 * Arguments (spec.h): [VID:PID|BUS.ADDR][,nolz4][,format=NAME][,WxH].
 *
 * A present copies the damage into the backend's XRGB8888 staging frame,
 * builds the flush plan from it and starts the transfers, SET_BUFFER then
 * (with STATUS_ON_SET) GET_STATUS then the bulk OUT, band after band,
 * asynchronously: present returns at once and the presented listener is
 * called when the last transfer has completed; -EBUSY while a flush is in
 * flight. The libusb descriptors and a timer are one epoll set, the fd the
 * daemon polls. A transfer that times out (5 s control, 3 s bulk) is sent
 * once more; a second timeout fails the flush. A flush that fails otherwise
 * (an error status, a stall, which asks GET_STATUS and clears the halt, a
 * short write) is sent again once from its first band; failed again, it is
 * logged and reported as presented, and the next present sends the whole
 * frame. Power and brightness requests that arrive during a flush wait for
 * its end.
 *
 * An fd of libusb's that epoll refuses (a regular file, always ready to
 * poll(); umockdev's usbfs node is one) is polled every 2 ms by the timer
 * while a flush is in flight.
 *
 * Unplugged (a transfer or request ends with no device, or libusb's hotplug
 * says it left), the backend keeps serving: presents update the staging
 * frame and are reported at once. A timer looks for the device every 500 ms
 * (hotplug events, where libusb has them, only hasten that: a guest without
 * udevd has none, and there a libusb context never lists a device that
 * arrived after it was made, so a rescan that finds nothing makes a new
 * context and looks again); back with the same mode, it is probed and
 * enabled again and sent the whole staging frame.
 */
#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include "backend.h"
#include "backends.h"
#include "clock.h"
#include "convert.h"
#include "gud_device.h"
#include "gud_flush.h"
#include "log.h"
#include "proto.h"
#include "spec.h"

#define GUD_RESCAN_MS 500
#define GUD_SPIN_MS 2
#define GUD_MAX_UNWATCHED 4

enum step { STEP_IDLE, STEP_SET_BUFFER, STEP_STATUS, STEP_BULK };

struct backend {
	struct backend_listener listener;
	struct backend_desc desc;
	struct gud_spec want;
	libusb_context *ctx;
	struct gud_device dev;
	int epfd, timerfd;
	/* libusb's fds epoll refuses (regular files: always ready to poll()), polled by the timer.
	 */
	int unwatched[GUD_MAX_UNWATCHED];
	unsigned nunwatched;
	bool hotplug_on;
	libusb_hotplug_callback_handle hotplug;
	bool left, arrived; /* hotplug said so, seen after the event handling */
	uint32_t *staging;  /* the whole frame, XRGB8888, desc.width a row */
	struct gud_flush_params params;
	struct gud_flush_plan plan;
	/* The flush in flight. */
	struct libusb_transfer *ctrl, *bulk;
	uint8_t ctrl_buf[LIBUSB_CONTROL_SETUP_SIZE + sizeof(struct gud_set_buffer)];
	struct libusb_transfer *done; /* completed, not yet looked at */
	enum step step;
	size_t band;
	unsigned attempt, polls;
	bool resent;	 /* the current transfer timed out once */
	bool report;	 /* a present's flush (not a replug's) */
	bool resend_all; /* the device missed frames: send the whole next one */
	bool blanked;
	int pending_blank;	/* -1, or a blank request waiting for the flush */
	int pending_brightness; /* -1, or a brightness waiting for the flush */
	uint64_t frame;
};

static void arm_timer(struct backend *b, int ms)
{
	struct timespec t = {ms / 1000, (long)(ms % 1000) * 1000000};
	struct itimerspec it = {t, t};

	timerfd_settime(b->timerfd, 0, &it, NULL);
}

/*
 * The timer: every 500 ms while the display is gone (a rescan); every 2 ms
 * while a flush is in flight on an fd epoll cannot watch; else off.
 */
static void update_timer(struct backend *b)
{
	if (!b->dev.handle)
		arm_timer(b, GUD_RESCAN_MS);
	else if (b->nunwatched && b->step != STEP_IDLE)
		arm_timer(b, GUD_SPIN_MS);
	else
		arm_timer(b, 0);
}

static uint32_t epoll_events(short events)
{
	return (events & POLLIN ? EPOLLIN : 0) | (events & POLLOUT ? EPOLLOUT : 0);
}

static void fd_added(int fd, short events, void *data)
{
	struct backend *b = data;
	struct epoll_event ev = {.events = epoll_events(events), .data.fd = fd};

	int ret = epoll_ctl(b->epfd, EPOLL_CTL_ADD, fd, &ev);

	if (ret && errno == EEXIST)
		ret = epoll_ctl(b->epfd, EPOLL_CTL_MOD, fd, &ev);
	if (ret && errno == EPERM && b->nunwatched < GUD_MAX_UNWATCHED) {
		log_debug("gud backend: fd %d cannot be watched; polled while flushing", fd);
		b->unwatched[b->nunwatched++] = fd;
	} else if (ret) {
		log_warn("gud backend: cannot watch libusb's fd %d: %s", fd, strerror(errno));
	}
}

static void fd_removed(int fd, void *data)
{
	struct backend *b = data;

	epoll_ctl(b->epfd, EPOLL_CTL_DEL, fd, NULL);
	for (unsigned i = 0; i < b->nunwatched; i++) {
		if (b->unwatched[i] == fd)
			b->unwatched[i--] = b->unwatched[--b->nunwatched];
	}
}

/* Watch the libusb context's fds in the epoll set, and hear of those it adds later. */
static int watch_libusb(struct backend *b)
{
	const struct libusb_pollfd **fds;

	libusb_set_pollfd_notifiers(b->ctx, fd_added, fd_removed, b);
	fds = libusb_get_pollfds(b->ctx);
	if (!fds)
		return -ENOMEM;
	for (size_t i = 0; fds[i]; i++)
		fd_added(fds[i]->fd, fds[i]->events, b);
	libusb_free_pollfds(fds);
	return 0;
}

/* Take the libusb context's fds out of the epoll set. */
static void unwatch_libusb(struct backend *b)
{
	const struct libusb_pollfd **fds;

	libusb_set_pollfd_notifiers(b->ctx, NULL, NULL, NULL);
	fds = libusb_get_pollfds(b->ctx);
	for (size_t i = 0; fds && fds[i]; i++)
		epoll_ctl(b->epfd, EPOLL_CTL_DEL, fds[i]->fd, NULL);
	libusb_free_pollfds(fds);
	b->nunwatched = 0;
}

static int watch_fds(struct backend *b)
{
	struct epoll_event ev = {.events = EPOLLIN, .data.fd = b->timerfd};

	if (epoll_ctl(b->epfd, EPOLL_CTL_ADD, b->timerfd, &ev))
		return -errno;
	return watch_libusb(b);
}

static int on_hotplug(libusb_context *ctx, libusb_device *dev, libusb_hotplug_event ev, void *data)
{
	struct backend *b = data;

	(void)ctx;
	if (ev == LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT && b->dev.handle &&
	    dev == libusb_get_device(b->dev.handle))
		b->left = true;
	else if (ev == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED)
		b->arrived = true;
	return 0;
}

static void watch_hotplug(struct backend *b)
{
	if (!libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG))
		return;
	b->hotplug_on = libusb_hotplug_register_callback(b->ctx,
							 LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED |
								 LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT,
							 0, b->dev.vid, b->dev.pid,
							 LIBUSB_HOTPLUG_MATCH_ANY, on_hotplug, b,
							 &b->hotplug) == 0;
}

static void on_transfer(struct libusb_transfer *t)
{
	struct backend *b = t->user_data;

	b->done = t;
}

/* The control transfer of the current step: SET_BUFFER of the band, or GET_STATUS. */
static int submit_control(struct backend *b)
{
	const struct gud_flush_band *band = &b->plan.band[b->band];
	bool status = b->step == STEP_STATUS;

	libusb_fill_control_setup(b->ctrl_buf, status ? GUD_REQTYPE_IN : GUD_REQTYPE_OUT,
				  status ? GUD_REQ_GET_STATUS : GUD_REQ_SET_BUFFER, 0, b->dev.iface,
				  status ? 1 : sizeof(band->req));
	if (!status)
		memcpy(b->ctrl_buf + LIBUSB_CONTROL_SETUP_SIZE, &band->req, sizeof(band->req));
	libusb_fill_control_transfer(b->ctrl, b->dev.handle, b->ctrl_buf, on_transfer, b,
				     GUD_CONTROL_TIMEOUT_MS);
	return libusb_submit_transfer(b->ctrl);
}

static int submit(struct backend *b)
{
	const struct gud_flush_band *band = &b->plan.band[b->band];

	if (b->step != STEP_BULK)
		return submit_control(b);
	libusb_fill_bulk_transfer(b->bulk, b->dev.handle, b->dev.ep_out,
				  b->plan.data + band->offset, (int)band->size, on_transfer, b,
				  GUD_BULK_TIMEOUT_MS);
	return libusb_submit_transfer(b->bulk);
}

static void device_gone(struct backend *b)
{
	if (!b->dev.handle)
		return;
	log_warn("gud backend: the display at %u.%u is gone; looking for it every %d ms",
		 b->dev.bus, b->dev.addr, GUD_RESCAN_MS);
	gud_device_close(&b->dev, false);
	b->left = false;
	b->resend_all = true;
	update_timer(b);
}

/* Power requests that waited for the flush. */
static void apply_pending(struct backend *b)
{
	int blank = b->pending_blank, percent = b->pending_brightness;

	b->pending_blank = b->pending_brightness = -1;
	if (blank >= 0 && b->dev.handle && gud_device_display(&b->dev, !blank) == -ENODEV)
		device_gone(b);
	if (percent >= 0 && b->dev.handle &&
	    gud_device_set_brightness(&b->dev, (unsigned)percent) == -ENODEV)
		device_gone(b);
}

static void flush_done(struct backend *b)
{
	bool report = b->report;

	b->step = STEP_IDLE;
	apply_pending(b);
	if (report) {
		b->frame++;
		b->listener.presented(b->listener.data, b->frame, clock_now_ns());
	}
}

static void start_flush(struct backend *b);

/* A submit or transfer failed with libusb error err: retry, give up or go. */
static void flush_failed(struct backend *b, const char *what, int err)
{
	if (err == LIBUSB_ERROR_NO_DEVICE) {
		device_gone(b);
		flush_done(b);
		return;
	}
	if (b->attempt == 0 && err != LIBUSB_ERROR_TIMEOUT) {
		log_warn("gud backend: flush failed (%s at band %zu of %zu); sending it again",
			 what, b->band + 1, b->plan.nbands);
		b->attempt = 1;
		start_flush(b);
		return;
	}
	log_error("gud backend: flush failed (%s at band %zu of %zu); the next frame goes whole",
		  what, b->band + 1, b->plan.nbands);
	b->resend_all = true;
	flush_done(b);
}

static void go(struct backend *b, enum step step)
{
	int ret;

	b->step = step;
	b->resent = false;
	ret = submit(b);
	if (ret)
		flush_failed(b, libusb_error_name(ret), ret);
}

static void start_flush(struct backend *b)
{
	b->band = 0;
	b->polls = 0;
	if (b->plan.nbands == 0) {
		flush_done(b);
		return;
	}
	go(b, STEP_SET_BUFFER);
}

/* A stall: ask what the device says, clear the bulk endpoint's halt. */
static void stall(struct backend *b, enum step step)
{
	int s = gud_device_status(&b->dev);

	log_warn("gud backend: %s stalled (device status %d)",
		 step == STEP_BULK ? "bulk OUT" : "SET_BUFFER", s);
	if (step == STEP_BULK)
		libusb_clear_halt(b->dev.handle, b->dev.ep_out);
	flush_failed(b, "stall", s == -ENODEV ? LIBUSB_ERROR_NO_DEVICE : LIBUSB_ERROR_PIPE);
}

/* The transfer of the current step completed: check it and go on. */
static void step_completed(struct backend *b)
{
	const struct gud_flush_band *band = &b->plan.band[b->band];
	uint8_t status = b->ctrl_buf[LIBUSB_CONTROL_SETUP_SIZE];
	bool status_on_set = b->dev.desc.flags & GUD_DISPLAY_FLAG_STATUS_ON_SET;

	switch (b->step) {
	case STEP_SET_BUFFER:
		if (b->ctrl->actual_length != (int)sizeof(band->req))
			flush_failed(b, "short SET_BUFFER", LIBUSB_ERROR_IO);
		else
			go(b, status_on_set ? STEP_STATUS : STEP_BULK);
		return;
	case STEP_STATUS:
		if (b->ctrl->actual_length == 1 && status == GUD_STATUS_OK) {
			b->polls = 0;
			go(b, STEP_BULK);
		} else if (b->ctrl->actual_length == 1 && status == GUD_STATUS_BUSY &&
			   ++b->polls < GUD_BUSY_POLLS) {
			go(b, STEP_STATUS);
		} else {
			log_warn("gud backend: SET_BUFFER: device status %d", status);
			flush_failed(b, "error status", LIBUSB_ERROR_IO);
		}
		return;
	case STEP_BULK:
		if ((size_t)b->bulk->actual_length != band->size) {
			log_warn("gud backend: short write, %d of %zu bytes",
				 b->bulk->actual_length, band->size);
			flush_failed(b, "short write", LIBUSB_ERROR_IO);
		} else if (++b->band < b->plan.nbands) {
			go(b, STEP_SET_BUFFER);
		} else {
			flush_done(b);
		}
		return;
	case STEP_IDLE:
		return;
	}
}

static void transfer_finished(struct backend *b, struct libusb_transfer *t)
{
	switch (t->status) {
	case LIBUSB_TRANSFER_COMPLETED:
		step_completed(b);
		break;
	case LIBUSB_TRANSFER_TIMED_OUT:
		if (!b->resent) {
			log_warn("gud backend: transfer timed out; sending it once more");
			b->resent = true;
			int ret = libusb_submit_transfer(t);

			if (ret)
				flush_failed(b, libusb_error_name(ret), ret);
		} else {
			flush_failed(b, "timeout", LIBUSB_ERROR_TIMEOUT);
		}
		break;
	case LIBUSB_TRANSFER_STALL:
		stall(b, b->step);
		break;
	case LIBUSB_TRANSFER_NO_DEVICE:
		flush_failed(b, "no device", LIBUSB_ERROR_NO_DEVICE);
		break;
	default:
		/* Cancelled (the device left) or an I/O error. */
		flush_failed(b, "transfer error",
			     b->left ? LIBUSB_ERROR_NO_DEVICE : LIBUSB_ERROR_IO);
		break;
	}
}

/* Look at what completed, and at a hotplug departure (cancelling the transfer in flight). */
static void settle(struct backend *b)
{
	while (b->done) {
		struct libusb_transfer *t = b->done;

		b->done = NULL;
		transfer_finished(b, t);
	}
	if (!b->left)
		return;
	if (b->step == STEP_IDLE)
		device_gone(b);
	else
		libusb_cancel_transfer(b->step == STEP_BULK ? b->bulk : b->ctrl);
}

static void full_damage(const struct backend *b, struct damage *d)
{
	damage_clear(d);
	damage_add(d, raster_rect_of_size((int32_t)b->desc.width, (int32_t)b->desc.height));
}

/* Start the flush of damage from the staging frame; report: a present's, to be reported. */
static int send(struct backend *b, const struct damage *damage, bool report)
{
	struct damage all;
	int ret;

	if (b->resend_all || (b->dev.desc.flags & GUD_DISPLAY_FLAG_FULL_UPDATE)) {
		full_damage(b, &all);
		damage = &all;
	}
	ret = gud_flush_plan_build(&b->plan, &b->params, b->staging, (int32_t)b->desc.width,
				   damage);
	if (ret) {
		log_error("gud backend: flush plan: %s", strerror(-ret));
		return ret;
	}
	b->resend_all = false;
	b->report = report;
	b->attempt = 0;
	start_flush(b);
	return 0;
}

/*
 * A fresh libusb context in place of the old one, with nothing in flight
 * and no device open: where no udevd sends events (a guest, a container),
 * a context's device list never gains a device that arrived after it was
 * made, while a new context reads the list anew. 0 or -errno.
 */
static int renew_context(struct backend *b)
{
	struct libusb_transfer *ctrl = libusb_alloc_transfer(0), *bulk = libusb_alloc_transfer(0);
	libusb_context *fresh = NULL;
	int ret = ctrl && bulk ? libusb_init(&fresh) : LIBUSB_ERROR_NO_MEM;

	if (ret) {
		libusb_free_transfer(ctrl);
		libusb_free_transfer(bulk);
		return gud_errno(ret);
	}
	if (b->hotplug_on)
		libusb_hotplug_deregister_callback(b->ctx, b->hotplug);
	b->hotplug_on = false;
	unwatch_libusb(b);
	/* A transfer once submitted holds its device, which dies with the context. */
	libusb_free_transfer(b->ctrl);
	libusb_free_transfer(b->bulk);
	libusb_exit(b->ctx);
	b->ctx = fresh;
	b->ctrl = ctrl;
	b->bulk = bulk;
	watch_hotplug(b);
	return watch_libusb(b);
}

/* The timer or hotplug: is the display back, with the same mode and format? */
static void reopen(struct backend *b)
{
	struct gud_spec same = {.lz4 = b->want.lz4,
				.format = b->dev.format,
				.width = b->desc.width,
				.height = b->desc.height};
	struct gud_device fresh = b->dev;
	struct damage all;

	if (gud_device_open(&fresh, b->ctx, &same, b->dev.vid, b->dev.pid, true) &&
	    (b->step != STEP_IDLE || renew_context(b) ||
	     gud_device_open(&fresh, b->ctx, &same, b->dev.vid, b->dev.pid, true)))
		return;
	fresh.brightness = b->dev.brightness;
	if (gud_device_enable(&fresh, !b->blanked)) {
		gud_device_close(&fresh, false);
		return;
	}
	b->dev = fresh;
	log_info("gud backend: the display is back at %u.%u; sending the whole frame", b->dev.bus,
		 b->dev.addr);
	full_damage(b, &all);
	send(b, &all, false);
}

static uint32_t proto_format_of(uint8_t format)
{
	switch (format) {
	case GUD_FORMAT_RGB565:
		return PROTO_FORMAT_RGB565;
	case GUD_FORMAT_RGB888:
		return PROTO_FORMAT_RGB888;
	case GUD_FORMAT_ARGB8888:
		return PROTO_FORMAT_ARGB8888;
	}
	/* XRGB8888, and the formats the protocol has no name for: the frame's own. */
	return PROTO_FORMAT_XRGB8888;
}

static void cancel_and_wait(struct backend *b)
{
	struct timeval tv = {0, 10000};

	if (b->step == STEP_IDLE)
		return;
	libusb_cancel_transfer(b->step == STEP_BULK ? b->bulk : b->ctrl);
	for (int i = 0; i < 500 && !b->done; i++)
		libusb_handle_events_timeout_completed(b->ctx, &tv, NULL);
	b->step = STEP_IDLE;
	b->done = NULL;
}

static void gud_destroy(struct backend *b)
{
	if (!b)
		return;
	if (b->ctx) {
		cancel_and_wait(b);
		if (b->hotplug_on)
			libusb_hotplug_deregister_callback(b->ctx, b->hotplug);
		gud_device_close(&b->dev, true);
		libusb_set_pollfd_notifiers(b->ctx, NULL, NULL, NULL);
	}
	libusb_free_transfer(b->ctrl);
	libusb_free_transfer(b->bulk);
	if (b->ctx)
		libusb_exit(b->ctx);
	if (b->epfd >= 0)
		close(b->epfd);
	if (b->timerfd >= 0)
		close(b->timerfd);
	gud_flush_plan_finish(&b->plan);
	free(b->staging);
	free(b);
}

static int setup(struct backend *b, const char *args)
{
	int ret = spec_parse_gud(args, &b->want);

	if (ret)
		return ret;
	ret = libusb_init(&b->ctx);
	if (ret) {
		b->ctx = NULL;
		log_error("gud backend: libusb: %s", libusb_error_name(ret));
		return gud_errno(ret);
	}
	b->epfd = epoll_create1(EPOLL_CLOEXEC);
	b->timerfd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
	b->ctrl = libusb_alloc_transfer(0);
	b->bulk = libusb_alloc_transfer(0);
	if (b->epfd < 0 || b->timerfd < 0)
		return -errno;
	if (!b->ctrl || !b->bulk)
		return -ENOMEM;
	ret = watch_fds(b);
	if (ret == 0)
		ret = gud_device_open(&b->dev, b->ctx, &b->want, 0, 0, false);
	if (ret == 0 && (ret = gud_device_enable(&b->dev, true)))
		log_error("gud backend: enabling the display: %s", strerror(-ret));
	return ret;
}

static struct backend *gud_create(const char *args, const struct backend_listener *l)
{
	struct backend *b = calloc(1, sizeof(*b));

	if (!b)
		return NULL;
	b->epfd = b->timerfd = -1;
	b->pending_blank = b->pending_brightness = -1;
	b->listener = *l;
	if (setup(b, args))
		goto fail;
	b->desc = (struct backend_desc){b->dev.mode.hdisplay, b->dev.mode.vdisplay,
					proto_format_of(b->dev.format)};
	b->staging = calloc((size_t)b->desc.width * b->desc.height, sizeof(*b->staging));
	if (!b->staging)
		goto fail;
	b->params = (struct gud_flush_params){
		.format = b->dev.format,
		.width = b->desc.width,
		.height = b->desc.height,
		.max_buffer_size = b->dev.desc.max_buffer_size,
		.lz4 = b->want.lz4 && (b->dev.desc.compression & GUD_COMPRESSION_LZ4),
		.mode = GUD_FLUSH_RECTS,
	};
	/* What the display shows is unknown until a whole frame is sent. */
	b->resend_all = true;
	watch_hotplug(b);
	log_info("gud backend: %04x:%04x at %u.%u, %ux%u %s%s%s", b->dev.vid, b->dev.pid,
		 b->dev.bus, b->dev.addr, b->desc.width, b->desc.height,
		 gud_format_name(b->dev.format), b->params.lz4 ? ", LZ4" : "",
		 b->dev.desc.flags & GUD_DISPLAY_FLAG_STATUS_ON_SET ? ", status on set" : "");
	return b;
fail:
	gud_destroy(b);
	return NULL;
}

static void gud_describe(const struct backend *b, struct backend_desc *out)
{
	*out = b->desc;
}

static int gud_fd(const struct backend *b)
{
	return b->epfd;
}

static void stage(struct backend *b, const uint32_t *frame, int32_t stride,
		  const struct damage *damage)
{
	struct raster_rect all =
		raster_rect_of_size((int32_t)b->desc.width, (int32_t)b->desc.height);

	for (size_t k = 0; k < damage->n; k++) {
		struct raster_rect r = raster_rect_intersect(damage->r[k], all);

		for (int32_t y = r.y0; y < r.y1; y++)
			convert_row_xrgb(b->staging + (size_t)y * b->desc.width + r.x0,
					 frame + (size_t)y * (size_t)stride + r.x0,
					 (size_t)(r.x1 - r.x0));
	}
}

static int gud_present(struct backend *b, const uint32_t *frame, int32_t stride,
		       const struct damage *damage)
{
	int ret;

	if (b->step != STEP_IDLE)
		return -EBUSY;
	stage(b, frame, stride, damage);
	if (!b->dev.handle) {
		b->frame++;
		b->listener.presented(b->listener.data, b->frame, clock_now_ns());
		return 0;
	}
	ret = send(b, damage, true);
	update_timer(b);
	return ret;
}

static int gud_dispatch(struct backend *b)
{
	struct epoll_event ev[16];
	struct timeval zero = {0, 0};
	bool rescan = false;
	int n = epoll_wait(b->epfd, ev, 16, 0), ret;

	if (n < 0)
		return errno == EINTR ? 0 : -errno;
	for (int i = 0; i < n; i++) {
		uint64_t expirations;

		if (ev[i].data.fd == b->timerfd && read(b->timerfd, &expirations, 8) == 8)
			rescan = true;
	}
	ret = libusb_handle_events_timeout_completed(b->ctx, &zero, NULL);
	settle(b);
	rescan = rescan || b->arrived;
	b->arrived = false;
	if (rescan && !b->dev.handle)
		reopen(b);
	update_timer(b);
	return ret ? gud_errno(ret) : 0;
}

static int gud_blank(struct backend *b, bool blank)
{
	int ret;

	b->blanked = blank;
	if (!b->dev.handle)
		return 0;
	if (b->step != STEP_IDLE) {
		b->pending_blank = blank;
		return 0;
	}
	ret = gud_device_display(&b->dev, !blank);
	if (ret == -ENODEV)
		device_gone(b);
	return ret == -ENODEV ? 0 : ret;
}

static int gud_set_brightness(struct backend *b, unsigned percent)
{
	int ret;

	if (!b->dev.has_backlight)
		return -ENOTSUP;
	if (percent > 100)
		return -EINVAL;
	if (!b->dev.handle) {
		b->dev.brightness = percent;
		return 0;
	}
	if (b->step != STEP_IDLE) {
		b->pending_brightness = (int)percent;
		return 0;
	}
	ret = gud_device_set_brightness(&b->dev, percent);
	if (ret == -ENODEV)
		device_gone(b);
	return ret == -ENODEV ? 0 : ret;
}

const struct backend_impl backend_gud = {
	.name = "gud",
	.usage = "gud[:VID:PID|:BUS.ADDR][,nolz4][,format=NAME][,WxH]  USB display (GUD) over "
		 "libusb, default the first of 1d50:614d or 16d0:10a9, its preferred mode and "
		 "richest format, LZ4 when offered; NAME: " GUD_FORMAT_NAMES,
	.create = gud_create,
	.destroy = gud_destroy,
	.describe = gud_describe,
	.fd = gud_fd,
	.present = gud_present,
	.dispatch = gud_dispatch,
	.blank = gud_blank,
	.set_brightness = gud_set_brightness,
};
