/* SPDX-License-Identifier: MIT */
/*
 * The drm backend: KMS with two dumb buffers and page flips.
 *
 * Arguments (spec.h): [DEVICE][:CONNECTOR][:WxH[@HZ]][,rgb565|,xrgb8888][,nodither].
 * RGB565 is dithered (4x4 ordered) unless nodither is given.
 * The defaults are /dev/dri/card0, its first connected connector and that
 * connector's preferred mode. The buffers are only ever written: each
 * present converts into the buffer about to be shown the damage it missed
 * (damage_ages), then queues a page flip whose event reports the frame on
 * screen. The backend's fd is an epoll set of the DRM fd and a timer that
 * catches a flip event that never comes.
 *
 * Without DRM master (another process holds it) present returns -EBUSY;
 * once master is ours again the CRTC is set anew and both buffers are
 * redrawn whole. The CRTC found at start is restored on exit.
 *
 * Blanking sets the connector's DPMS property (the legacy modesetting this
 * backend does; atomic drivers turn the CRTC's ACTIVE off for it). While
 * blanked no flip is queued (an inactive CRTC refuses flip events): a
 * present converts into the hidden buffer, which becomes the front one
 * at once, and is reported on screen then. Unblanking sets DPMS on and
 * shows the front buffer with a mode set; so does the exit, before the
 * CRTC is restored.
 */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/mman.h>
#include <sys/timerfd.h>
#include <unistd.h>
#include <drm_fourcc.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include "backend.h"
#include "clock.h"
#include "damage.h"
#include "log.h"
#include "backends.h"
#include "proto.h"
#include "spec.h"

#define DRM_FLIP_TIMEOUT_MS 1000
#define DRM_MASTER_RETRY_MS 200

struct drm_buf {
	uint32_t handle, fb_id, pitch;
	uint64_t size;
	uint8_t *map;
};

struct backend {
	struct backend_listener listener;
	struct backend_desc desc;
	struct drm_spec want;
	int fd, epfd, timerfd;
	uint32_t conn_id, crtc_id;
	char conn_name[32];
	drmModeModeInfo mode;
	drmModeCrtc *saved_crtc;
	struct drm_buf buf[2];
	unsigned front; /* the buffer on screen (or about to be, after a set) */
	bool flip_pending;
	uint64_t flip_bytes; /* written into the buffer of the pending flip */
	bool crtc_set;	     /* our buffer is on the CRTC since we last got master */
	bool blanked;	     /* DPMS off: presents are not flipped */
	uint64_t frame;
	struct damage_ages ages;
};

/* "Virtual-1", "VGA-1" …: the names the kernel and other tools use. */
static void connector_name(const drmModeConnector *c, char *out, size_t size)
{
	const char *type = drmModeGetConnectorTypeName(c->connector_type);

	snprintf(out, size, "%s-%u", type ? type : "Unknown", c->connector_type_id);
}

static bool connector_fits(const drmModeConnector *c, const char *wanted)
{
	char name[64];

	if (!wanted)
		return c->connection == DRM_MODE_CONNECTED && c->count_modes > 0;
	connector_name(c, name, sizeof(name));
	return strcmp(name, wanted) == 0;
}

static drmModeConnector *find_connector(int fd, const drmModeRes *res, const char *wanted)
{
	for (int i = 0; i < res->count_connectors; i++) {
		drmModeConnector *c = drmModeGetConnector(fd, res->connectors[i]);

		if (c && connector_fits(c, wanted))
			return c;
		drmModeFreeConnector(c);
	}
	if (wanted)
		log_error("drm backend: no connector named %s", wanted);
	else
		log_error("drm backend: no connected connector with modes");
	return NULL;
}

static bool mode_fits(const drmModeModeInfo *m, const struct drm_spec *w)
{
	if (!w->width)
		return m->type & DRM_MODE_TYPE_PREFERRED;
	return m->hdisplay == w->width && m->vdisplay == w->height &&
	       (!w->hz || m->vrefresh == w->hz);
}

static int pick_mode(const drmModeConnector *c, const struct drm_spec *w, drmModeModeInfo *out)
{
	for (int i = 0; i < c->count_modes; i++) {
		if (mode_fits(&c->modes[i], w)) {
			*out = c->modes[i];
			return 0;
		}
	}
	if (!w->width && c->count_modes > 0) {
		*out = c->modes[0];
		return 0;
	}
	char rate[16] = "";

	if (w->hz)
		snprintf(rate, sizeof(rate), "@%u", w->hz);
	log_error("drm backend: mode %ux%u%s not offered; the connector offers:", w->width,
		  w->height, rate);
	for (int i = 0; i < c->count_modes; i++)
		log_error("drm backend:   %s@%u", c->modes[i].name, c->modes[i].vrefresh);
	return -EINVAL;
}

/* The CRTC the connector's encoder drives, or the first one an encoder can drive. */
static int find_crtc(int fd, const drmModeRes *res, const drmModeConnector *c)
{
	drmModeEncoder *enc = c->encoder_id ? drmModeGetEncoder(fd, c->encoder_id) : NULL;
	int crtc = enc && enc->crtc_id ? (int)enc->crtc_id : -ENOENT;

	drmModeFreeEncoder(enc);
	for (int i = 0; crtc < 0 && i < c->count_encoders; i++) {
		enc = drmModeGetEncoder(fd, c->encoders[i]);
		for (int j = 0; enc && crtc < 0 && j < res->count_crtcs; j++) {
			if (enc->possible_crtcs & (1u << j))
				crtc = (int)res->crtcs[j];
		}
		drmModeFreeEncoder(enc);
	}
	if (crtc < 0)
		log_error("drm backend: no CRTC can drive the connector");
	return crtc;
}

static bool plane_offers(const drmModePlane *p, uint32_t fourcc)
{
	for (uint32_t i = 0; i < p->count_formats; i++) {
		if (p->formats[i] == fourcc)
			return true;
	}
	return false;
}

static bool plane_is_primary(int fd, uint32_t plane_id)
{
	drmModeObjectProperties *props =
		drmModeObjectGetProperties(fd, plane_id, DRM_MODE_OBJECT_PLANE);
	bool primary = false;

	for (uint32_t i = 0; props && i < props->count_props; i++) {
		drmModePropertyRes *prop = drmModeGetProperty(fd, props->props[i]);

		if (prop && strcmp(prop->name, "type") == 0)
			primary = props->prop_values[i] == DRM_PLANE_TYPE_PRIMARY;
		drmModeFreeProperty(prop);
	}
	drmModeFreeObjectProperties(props);
	return primary;
}

/* The primary plane of the CRTC with index crtc_index, or NULL. */
static drmModePlane *primary_plane(int fd, unsigned crtc_index)
{
	drmModePlaneRes *planes = drmModeGetPlaneResources(fd);
	drmModePlane *found = NULL;

	for (uint32_t i = 0; planes && !found && i < planes->count_planes; i++) {
		drmModePlane *p = drmModeGetPlane(fd, planes->planes[i]);

		if (p && (p->possible_crtcs & (1u << crtc_index)) &&
		    plane_is_primary(fd, p->plane_id))
			found = p;
		else
			drmModeFreePlane(p);
	}
	drmModeFreePlaneResources(planes);
	return found;
}

static unsigned crtc_index(const drmModeRes *res, uint32_t crtc_id)
{
	for (int i = 0; i < res->count_crtcs; i++) {
		if (res->crtcs[i] == crtc_id)
			return (unsigned)i;
	}
	return 0;
}

/*
 * XRGB8888 unless asked otherwise, the driver prefers 16-bit dumb buffers,
 * or the primary plane does not offer it.
 */
static uint32_t pick_format(struct backend *b, const drmModeRes *res)
{
	drmModePlane *plane = primary_plane(b->fd, crtc_index(res, b->crtc_id));
	uint64_t depth = 0;
	uint32_t format = PROTO_FORMAT_XRGB8888;

	drmGetCap(b->fd, DRM_CAP_DUMB_PREFERRED_DEPTH, &depth);
	if (depth == 16 || (plane && !plane_offers(plane, DRM_FORMAT_XRGB8888)))
		format = PROTO_FORMAT_RGB565;
	if (b->want.format)
		format = b->want.format;
	bool rgb565 = format == PROTO_FORMAT_RGB565;

	if (plane && !plane_offers(plane, rgb565 ? DRM_FORMAT_RGB565 : DRM_FORMAT_XRGB8888)) {
		log_error("drm backend: the primary plane does not offer %s",
			  rgb565 ? "RGB565" : "XRGB8888 (nor is RGB565 preferred)");
		format = 0;
	}
	drmModeFreePlane(plane);
	return format;
}

static int buf_create(int fd, struct drm_buf *buf, const struct backend_desc *d)
{
	uint32_t bpp = d->format == PROTO_FORMAT_RGB565 ? 16 : 32;
	uint32_t fourcc = bpp == 16 ? DRM_FORMAT_RGB565 : DRM_FORMAT_XRGB8888;
	uint64_t offset;

	if (drmModeCreateDumbBuffer(fd, d->width, d->height, bpp, 0, &buf->handle, &buf->pitch,
				    &buf->size))
		return -errno;
	uint32_t handles[4] = {buf->handle}, pitches[4] = {buf->pitch}, offsets[4] = {0};

	if (drmModeAddFB2(fd, d->width, d->height, fourcc, handles, pitches, offsets, &buf->fb_id,
			  0))
		return -errno;
	if (drmModeMapDumbBuffer(fd, buf->handle, &offset))
		return -errno;
	/* Write-only: scanout memory may be uncached and slow to read. */
	buf->map = mmap(NULL, buf->size, PROT_WRITE, MAP_SHARED, fd, (off_t)offset);
	if (buf->map == MAP_FAILED) {
		buf->map = NULL;
		return -errno;
	}
	return 0;
}

static void buf_destroy(int fd, struct drm_buf *buf)
{
	if (buf->map)
		munmap(buf->map, buf->size);
	if (buf->fb_id)
		drmModeRmFB(fd, buf->fb_id);
	if (buf->handle)
		drmModeDestroyDumbBuffer(fd, buf->handle);
}

/* Show buffer i with our mode; needs DRM master. */
static int set_crtc(struct backend *b, unsigned i)
{
	if (drmModeSetCrtc(b->fd, b->crtc_id, b->buf[i].fb_id, 0, 0, &b->conn_id, 1, &b->mode))
		return -errno;
	b->crtc_set = true;
	return 0;
}

static int choose_output(struct backend *b)
{
	drmModeRes *res = drmModeGetResources(b->fd);
	drmModeConnector *conn = res ? find_connector(b->fd, res, b->want.connector) : NULL;
	int ret = -ENODEV;

	if (!res)
		log_error("drm backend: %s is not a KMS device", b->want.device);
	if (!conn)
		goto out;
	ret = pick_mode(conn, &b->want, &b->mode);
	if (ret == 0)
		ret = find_crtc(b->fd, res, conn);
	if (ret < 0)
		goto out;
	b->crtc_id = (uint32_t)ret;
	b->conn_id = conn->connector_id;
	connector_name(conn, b->conn_name, sizeof(b->conn_name));
	b->desc = (struct backend_desc){b->mode.hdisplay, b->mode.vdisplay, pick_format(b, res)};
	ret = b->desc.format ? 0 : -EINVAL;
	b->saved_crtc = drmModeGetCrtc(b->fd, b->crtc_id);
out:
	drmModeFreeConnector(conn);
	drmModeFreeResources(res);
	return ret;
}

static int open_device(struct backend *b)
{
	uint64_t dumb = 0;

	b->fd = open(b->want.device, O_RDWR | O_CLOEXEC);
	if (b->fd < 0) {
		log_error("drm backend: %s: %s", b->want.device, strerror(errno));
		return -errno;
	}
	if (drmGetCap(b->fd, DRM_CAP_DUMB_BUFFER, &dumb)) {
		log_error("drm backend: %s is not a DRM device (%s)", b->want.device,
			  strerror(errno));
		return -ENODEV;
	}
	if (!dumb) {
		log_error("drm backend: %s offers no dumb buffers", b->want.device);
		return -ENOTSUP;
	}
	/* Universal planes show the primary plane and its formats. */
	drmSetClientCap(b->fd, DRM_CLIENT_CAP_UNIVERSAL_PLANES, 1);
	return 0;
}

static int watch(int epfd, int fd)
{
	struct epoll_event ev = {.events = EPOLLIN, .data.fd = fd};

	return epoll_ctl(epfd, EPOLL_CTL_ADD, fd, &ev) ? -errno : 0;
}

static int open_events(struct backend *b)
{
	b->epfd = epoll_create1(EPOLL_CLOEXEC);
	b->timerfd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
	if (b->epfd < 0 || b->timerfd < 0)
		return -errno;
	int ret = watch(b->epfd, b->fd);

	return ret ? ret : watch(b->epfd, b->timerfd);
}

/* Put back the CRTC as found: its framebuffer and mode, or switched off. */
static void restore_crtc(struct backend *b)
{
	drmModeCrtc *c = b->saved_crtc;
	bool on = c && c->mode_valid && c->buffer_id;

	if (!c || !b->crtc_set || !drmIsMaster(b->fd))
		return;
	if (drmModeSetCrtc(b->fd, c->crtc_id, on ? c->buffer_id : 0, c->x, c->y,
			   on ? &b->conn_id : NULL, on ? 1 : 0, on ? &c->mode : NULL))
		log_warn("drm backend: could not restore the previous CRTC: %s", strerror(errno));
}

/* The connector's DPMS property, 0 when it has none. */
static uint32_t dpms_property(const struct backend *b)
{
	drmModeObjectProperties *props =
		drmModeObjectGetProperties(b->fd, b->conn_id, DRM_MODE_OBJECT_CONNECTOR);
	uint32_t id = 0;

	for (uint32_t i = 0; props && !id && i < props->count_props; i++) {
		drmModePropertyRes *prop = drmModeGetProperty(b->fd, props->props[i]);

		if (prop && strcmp(prop->name, "DPMS") == 0)
			id = prop->prop_id;
		drmModeFreeProperty(prop);
	}
	drmModeFreeObjectProperties(props);
	return id;
}

static int set_dpms(struct backend *b, bool on)
{
	uint32_t prop = dpms_property(b);

	if (!prop) {
		log_warn("drm backend: %s has no DPMS property", b->conn_name);
		return -ENOTSUP;
	}
	if (drmModeConnectorSetProperty(b->fd, b->conn_id, prop,
					on ? DRM_MODE_DPMS_ON : DRM_MODE_DPMS_OFF)) {
		int err = errno;

		log_warn("drm backend: DPMS %s: %s", on ? "on" : "off", strerror(err));
		return -err;
	}
	return 0;
}

static void drm_destroy(struct backend *b)
{
	if (!b)
		return;
	if (b->fd >= 0) {
		if (b->blanked)
			set_dpms(b, true);
		restore_crtc(b);
		buf_destroy(b->fd, &b->buf[0]);
		buf_destroy(b->fd, &b->buf[1]);
		close(b->fd);
	}
	if (b->epfd >= 0)
		close(b->epfd);
	if (b->timerfd >= 0)
		close(b->timerfd);
	drmModeFreeCrtc(b->saved_crtc);
	spec_finish_drm(&b->want);
	free(b);
}

static int setup(struct backend *b, const char *args)
{
	int ret = spec_parse_drm(args, &b->want);

	if (ret == 0)
		ret = open_device(b);
	if (ret == 0)
		ret = choose_output(b);
	for (unsigned i = 0; ret == 0 && i < 2; i++) {
		ret = buf_create(b->fd, &b->buf[i], &b->desc);
		if (ret)
			log_error("drm backend: dumb buffer %ux%u: %s", b->desc.width,
				  b->desc.height, strerror(-ret));
	}
	if (ret == 0)
		ret = open_events(b);
	return ret;
}

static struct backend *drm_create(const char *args, const struct backend_listener *l)
{
	struct backend *b = calloc(1, sizeof(*b));

	if (!b)
		return NULL;
	b->fd = b->epfd = b->timerfd = -1;
	b->listener = *l;
	if (setup(b, args) < 0) {
		drm_destroy(b);
		return NULL;
	}
	damage_ages_init(&b->ages, 2, b->desc.width, b->desc.height);
	/* Both buffers start black (dumb buffers are zeroed); show one now. */
	if (set_crtc(b, b->front) < 0)
		log_warn("drm backend: %s: no DRM master yet, waiting for it", b->want.device);
	log_info("drm backend: %s %s %ux%u@%u %s", b->want.device, b->conn_name, b->desc.width,
		 b->desc.height, b->mode.vrefresh,
		 b->desc.format == PROTO_FORMAT_RGB565 ? "RGB565" : "XRGB8888");
	return b;
}

static void drm_describe(const struct backend *b, struct backend_desc *out)
{
	*out = b->desc;
}

static int drm_fd(const struct backend *b)
{
	return b->epfd;
}

static void arm_timer(struct backend *b, int ms)
{
	struct itimerspec t = {.it_value = {ms / 1000, (long)(ms % 1000) * 1000000}};

	timerfd_settime(b->timerfd, 0, &t, NULL);
}

/*
 * The display is ours: master held, our CRTC set. Else -EBUSY, with the
 * timer armed so that the daemon's next dispatch leads to another try.
 */
static int ensure_master(struct backend *b)
{
	if (b->crtc_set && drmIsMaster(b->fd))
		return 0;
	if (b->crtc_set) {
		log_warn("drm backend: lost DRM master; presents wait for it");
		b->crtc_set = false;
	}
	if ((!drmIsMaster(b->fd) && drmSetMaster(b->fd)) || set_crtc(b, b->front) < 0) {
		log_debug("drm backend: display not ours: %s", strerror(errno));
		arm_timer(b, DRM_MASTER_RETRY_MS);
		return -EBUSY;
	}
	log_info("drm backend: DRM master is ours; redrawing whole frames");
	damage_ages_invalidate(&b->ages);
	return 0;
}

static void flip_done(struct backend *b, uint64_t time_ns)
{
	b->flip_pending = false;
	b->front = 1 - b->front;
	arm_timer(b, 0);
	b->frame++;
	log_debug("drm backend: frame %llu on screen (buffer %u, %llu bytes written)",
		  (unsigned long long)b->frame, b->front, (unsigned long long)b->flip_bytes);
	b->listener.presented(b->listener.data, b->frame, time_ns);
}

/* Blanked: the frame goes into the hidden buffer, which is the front one from now. */
static int present_dark(struct backend *b, const uint32_t *frame, int32_t stride,
			const struct damage *damage, const struct backend_target *buf)
{
	b->flip_bytes = backend_upload(&b->ages, 1 - b->front, damage, frame, stride, buf);
	flip_done(b, clock_now_ns());
	return 0;
}

static int drm_present(struct backend *b, const uint32_t *frame, int32_t stride,
		       const struct damage *damage)
{
	unsigned back = 1 - b->front;
	struct backend_target buf = {b->buf[back].map, b->buf[back].pitch, b->desc.format,
				     b->want.dither};

	if (b->flip_pending)
		return -EBUSY;
	if (b->blanked)
		return present_dark(b, frame, stride, damage, &buf);
	if (ensure_master(b) < 0)
		return -EBUSY;
	b->flip_bytes = backend_upload(&b->ages, back, damage, frame, stride, &buf);
	if (drmModePageFlip(b->fd, b->crtc_id, b->buf[back].fb_id, DRM_MODE_PAGE_FLIP_EVENT, b)) {
		int err = errno;

		/* The buffer holds the frame; a later present flips to it. */
		damage_ages_invalidate(&b->ages);
		log_warn("drm backend: page flip: %s", strerror(err));
		return err == EACCES || err == EPERM || err == EBUSY ? -EBUSY : -err;
	}
	b->flip_pending = true;
	arm_timer(b, DRM_FLIP_TIMEOUT_MS);
	return 0;
}

static void on_flip(int fd, unsigned seq, unsigned sec, unsigned usec, void *data)
{
	struct backend *b = data;

	(void)fd;
	(void)seq;
	/* A flip already given up on by the timeout reports nothing more. */
	if (b->flip_pending)
		flip_done(b, (uint64_t)sec * 1000000000u + (uint64_t)usec * 1000u);
}

/*
 * The timer: without a flip pending it only wakes the daemon to present
 * again (and so to try for DRM master). With one, the flip event never
 * came: show the new buffer with a mode set and carry on.
 */
static void timer_expired(struct backend *b)
{
	uint64_t expirations;

	if (read(b->timerfd, &expirations, sizeof(expirations)) < 0 || !b->flip_pending)
		return;
	log_warn("drm backend: no page flip event after %d ms; setting the CRTC instead",
		 DRM_FLIP_TIMEOUT_MS);
	if (set_crtc(b, 1 - b->front) < 0)
		log_warn("drm backend: CRTC set after timeout: %s", strerror(errno));
	flip_done(b, clock_now_ns());
}

static int drm_dispatch(struct backend *b)
{
	drmEventContext ctx = {.version = 2, .page_flip_handler = on_flip};
	struct epoll_event ev[2];
	int n = epoll_wait(b->epfd, ev, 2, 0);

	if (n < 0)
		return -errno;
	for (int i = 0; i < n; i++) {
		if (ev[i].data.fd == b->timerfd)
			timer_expired(b);
		else if (drmHandleEvent(b->fd, &ctx))
			return -EIO;
	}
	return 0;
}

/*
 * DPMS off, or on again with the latest frame shown. Unblanked, presents
 * flip again whatever DPMS said (without master the next present waits
 * for it, and sets the CRTC then).
 */
static int drm_blank(struct backend *b, bool blank)
{
	bool was = b->blanked;
	int ret = set_dpms(b, !blank);

	if (blank && ret == 0)
		b->blanked = true;
	if (blank)
		return ret;
	b->blanked = false;
	if (ret == 0 && was && !b->flip_pending && drmIsMaster(b->fd) && set_crtc(b, b->front) < 0)
		log_warn("drm backend: showing the frame after DPMS on: %s", strerror(errno));
	return ret;
}

const struct backend_impl backend_drm = {
	.name = "drm",
	.usage = "drm[:DEVICE][:CONNECTOR][:WxH[@HZ]][,rgb565|,xrgb8888][,nodither]  KMS "
		 "page flips (default /dev/dri/card0, first connected connector, "
		 "preferred mode; RGB565 dithered)",
	.create = drm_create,
	.destroy = drm_destroy,
	.describe = drm_describe,
	.fd = drm_fd,
	.present = drm_present,
	.dispatch = drm_dispatch,
	.blank = drm_blank,
};
