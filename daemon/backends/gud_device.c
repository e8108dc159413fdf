/* SPDX-License-Identifier: MIT */
/* A GUD display on libusb: find, claim, probe, enable, control requests (see gud_device.h). */
#include <errno.h>
#include <string.h>
#include <time.h>

#include "gud_device.h"
#include "log.h"
#include "raster.h"

/* Warnings and errors of a rescan, where failing is expected, go to the debug level. */
#define say(d, level, ...) log_msg((d)->quiet ? LOG_LEVEL_DEBUG : (level), __VA_ARGS__)

int gud_errno(int e)
{
	switch (e) {
	case LIBUSB_ERROR_NO_DEVICE:
		return -ENODEV;
	case LIBUSB_ERROR_TIMEOUT:
		return -ETIMEDOUT;
	case LIBUSB_ERROR_PIPE:
		return -EPIPE;
	case LIBUSB_ERROR_NO_MEM:
		return -ENOMEM;
	case LIBUSB_ERROR_ACCESS:
		return -EACCES;
	case LIBUSB_ERROR_BUSY:
		return -EBUSY;
	case LIBUSB_ERROR_NOT_FOUND:
		return -ENOENT;
	case LIBUSB_ERROR_INVALID_PARAM:
		return -EINVAL;
	case LIBUSB_ERROR_NOT_SUPPORTED:
		return -ENOTSUP;
	case LIBUSB_ERROR_OVERFLOW:
		return -EOVERFLOW;
	}
	return -EIO;
}

static void sleep_ms(long ms)
{
	struct timespec ts = {0, ms * 1000000};

	nanosleep(&ts, NULL);
}

/* One control transfer, a timeout tried once more: bytes moved or a libusb error. */
static int control(struct gud_device *d, uint8_t type, uint8_t req, uint16_t value, void *data,
		   uint16_t len)
{
	int ret = LIBUSB_ERROR_TIMEOUT;

	for (int tries = 0; tries < 2 && ret == LIBUSB_ERROR_TIMEOUT; tries++)
		ret = libusb_control_transfer(d->handle, type, req, value, d->iface, data, len,
					      GUD_CONTROL_TIMEOUT_MS);
	return ret;
}

int gud_device_status(struct gud_device *d)
{
	for (unsigned i = 0; i < GUD_BUSY_POLLS; i++) {
		uint8_t s;
		int ret = control(d, GUD_REQTYPE_IN, GUD_REQ_GET_STATUS, 0, &s, 1);

		if (ret < 0)
			return gud_errno(ret);
		if (ret != 1)
			return -EPROTO;
		if (s != GUD_STATUS_BUSY)
			return s;
		sleep_ms(1);
	}
	return GUD_STATUS_BUSY;
}

/* After a stall: what the device says about it, logged. */
static int stalled(struct gud_device *d, uint8_t req)
{
	int s = gud_device_status(d);

	say(d, LOG_LEVEL_WARN, "gud backend: request 0x%02x stalled (device status %d)", req, s);
	return s == -ENODEV ? -ENODEV : -EPIPE;
}

/* An IN request: bytes read or -errno. */
static int get(struct gud_device *d, uint8_t req, uint16_t value, void *buf, uint16_t len)
{
	int ret = control(d, GUD_REQTYPE_IN, req, value, buf, len);

	if (ret == LIBUSB_ERROR_PIPE)
		return stalled(d, req);
	return ret < 0 ? gud_errno(ret) : ret;
}

/* A SET request, then with STATUS_ON_SET its status: 0 or -errno (logged). */
static int set(struct gud_device *d, uint8_t req, const void *data, uint16_t len)
{
	int ret = control(d, GUD_REQTYPE_OUT, req, 0, (void *)data, len), s;

	if (ret == LIBUSB_ERROR_PIPE)
		return stalled(d, req);
	if (ret < 0) {
		say(d, LOG_LEVEL_WARN, "gud backend: request 0x%02x: %s", req,
		    libusb_error_name(ret));
		return gud_errno(ret);
	}
	if (!(d->desc.flags & GUD_DISPLAY_FLAG_STATUS_ON_SET))
		return 0;
	s = gud_device_status(d);
	if (s == GUD_STATUS_OK)
		return 0;
	say(d, LOG_LEVEL_WARN, "gud backend: request 0x%02x: device status %d", req, s);
	return s < 0 ? s : s == GUD_STATUS_INVALID_PARAMETER ? -EINVAL : -EIO;
}

static int set_u8(struct gud_device *d, uint8_t req, uint8_t v)
{
	return set(d, req, &v, 1);
}

/* The first vendor-class interface (subclass, protocol 0) with a bulk OUT endpoint. */
static bool find_interface(libusb_device *dev, struct gud_device *d)
{
	struct libusb_config_descriptor *c;
	bool found = false;

	if (libusb_get_active_config_descriptor(dev, &c) &&
	    libusb_get_config_descriptor(dev, 0, &c))
		return false;
	for (uint8_t i = 0; !found && i < c->bNumInterfaces; i++) {
		const struct libusb_interface_descriptor *alt = c->interface[i].altsetting;

		if (c->interface[i].num_altsetting < 1 ||
		    alt->bInterfaceClass != GUD_INTERFACE_CLASS || alt->bInterfaceSubClass ||
		    alt->bInterfaceProtocol)
			continue;
		for (uint8_t e = 0; !found && e < alt->bNumEndpoints; e++) {
			const struct libusb_endpoint_descriptor *ep = &alt->endpoint[e];

			if ((ep->bmAttributes & LIBUSB_TRANSFER_TYPE_MASK) ==
				    LIBUSB_TRANSFER_TYPE_BULK &&
			    !(ep->bEndpointAddress & LIBUSB_ENDPOINT_IN)) {
				d->iface = alt->bInterfaceNumber;
				d->ep_out = ep->bEndpointAddress;
				found = true;
			}
		}
	}
	libusb_free_config_descriptor(c);
	return found;
}

static bool known_id(uint16_t vid, uint16_t pid)
{
	return (vid == GUD_VID_LINUX_GADGET && pid == GUD_PID_LINUX_GADGET) ||
	       (vid == GUD_VID_PICO && pid == GUD_PID_PICO);
}

static bool wanted(libusb_device *dev, const struct gud_spec *w, uint16_t only_vid,
		   uint16_t only_pid)
{
	struct libusb_device_descriptor dd;

	if (libusb_get_device_descriptor(dev, &dd))
		return false;
	if (only_vid)
		return dd.idVendor == only_vid && dd.idProduct == only_pid;
	if (w->bus)
		return libusb_get_bus_number(dev) == w->bus &&
		       libusb_get_device_address(dev) == w->addr;
	if (w->vid)
		return dd.idVendor == w->vid && dd.idProduct == w->pid;
	return known_id(dd.idVendor, dd.idProduct);
}

static int probe_descriptor(struct gud_device *d)
{
	struct gud_display_descriptor *g = &d->desc;
	int ret = get(d, GUD_REQ_GET_DESCRIPTOR, 0, g, sizeof(*g));

	if (ret < 0)
		return ret;
	if (ret != (int)sizeof(*g) || g->magic != GUD_DISPLAY_MAGIC)
		return -ENODATA;
	if (!g->version || !g->max_width || !g->max_height || g->min_width > g->max_width ||
	    g->min_height > g->max_height)
		return -EPROTO;
	return 0;
}

static uint8_t pick_format(const uint8_t *offered, int n, uint8_t want)
{
	static const uint8_t order[] = {
		GUD_FORMAT_RGB888, GUD_FORMAT_XRGB8888, GUD_FORMAT_ARGB8888, GUD_FORMAT_RGB565,
		GUD_FORMAT_RGB332, GUD_FORMAT_R8,	GUD_FORMAT_XRGB1111, GUD_FORMAT_R1,
	};

	for (size_t i = 0; i < sizeof(order); i++) {
		for (int k = 0; k < n; k++) {
			if (offered[k] == order[i] && (!want || want == order[i]))
				return order[i];
		}
	}
	return 0;
}

static int probe_formats(struct gud_device *d, uint8_t want)
{
	uint8_t f[GUD_FORMATS_MAX];
	int n = get(d, GUD_REQ_GET_FORMATS, 0, f, sizeof(f));

	if (n < 0)
		return n;
	d->format = pick_format(f, n, want);
	if (d->format)
		return 0;
	say(d, LOG_LEVEL_ERROR, "gud backend: the device offers %s",
	    want ? "not that format" : "no format we know");
	return -ENOTSUP;
}

/* Properties are optional: a device may have none, or refuse the request. */
static void probe_properties(struct gud_device *d)
{
	struct gud_property p[GUD_PROPERTIES_MAX];
	int n = get(d, GUD_REQ_GET_PROPERTIES, 0, p, sizeof(p));

	d->has_backlight = false;
	for (int i = 0; i < n / (int)sizeof(p[0]); i++) {
		if (p[i].prop == GUD_PROPERTY_BACKLIGHT_BRIGHTNESS) {
			d->has_backlight = true;
			d->brightness = p[i].val > 100 ? 100 : (unsigned)p[i].val;
		}
	}
}

static bool mode_fits(const struct gud_display_mode *m, const struct gud_spec *w)
{
	if (w->width)
		return m->hdisplay == w->width && m->vdisplay == w->height;
	return m->flags & GUD_MODE_FLAG_PREFERRED;
}

static bool mode_usable(const struct gud_display_mode *m)
{
	return m->hdisplay >= 1 && m->vdisplay >= 1 && m->hdisplay <= RASTER_MAX_DIM &&
	       m->vdisplay <= RASTER_MAX_DIM;
}

/* A connector's modes: the wanted one, else (no size asked) the first usable. */
static int connector_mode(struct gud_device *d, uint8_t index, const struct gud_spec *w)
{
	struct gud_display_mode m[GUD_MODES_MAX];
	uint8_t status;
	int n = get(d, GUD_REQ_GET_CONNECTOR_STATUS, index, &status, 1), first = -1;

	if (n < 0)
		return n;
	if (n == 1 && (status & GUD_CONNECTOR_STATUS_MASK) == GUD_CONNECTOR_STATUS_DISCONNECTED)
		return -ENOENT;
	n = get(d, GUD_REQ_GET_CONNECTOR_MODES, index, m, sizeof(m));
	if (n < 0)
		return n;
	for (int i = 0; i < n / (int)sizeof(m[0]); i++) {
		if (!mode_usable(&m[i]))
			continue;
		if (first < 0)
			first = i;
		if (mode_fits(&m[i], w)) {
			first = i;
			break;
		}
	}
	if (first < 0 || (w->width && !mode_fits(&m[first], w)))
		return -ENOENT;
	d->mode = m[first];
	d->connector = index;
	return 0;
}

static int probe_connectors(struct gud_device *d, const struct gud_spec *w)
{
	struct gud_connector c[GUD_CONNECTORS_MAX];
	int n = get(d, GUD_REQ_GET_CONNECTORS, 0, c, sizeof(c)), ret = -ENOENT;

	if (n < 0)
		return n;
	for (int i = 0; ret == -ENOENT && i < n / (int)sizeof(c[0]); i++)
		ret = connector_mode(d, (uint8_t)i, w);
	if (ret == -ENOENT && w->width)
		say(d, LOG_LEVEL_ERROR, "gud backend: no connected connector offers %ux%u",
		    w->width, w->height);
	else if (ret == -ENOENT)
		say(d, LOG_LEVEL_ERROR, "gud backend: no connected connector with a mode");
	return ret;
}

static int probe(struct gud_device *d, const struct gud_spec *w)
{
	int ret = probe_descriptor(d);

	if (ret == 0)
		ret = probe_formats(d, w->format);
	if (ret == 0) {
		probe_properties(d);
		ret = probe_connectors(d, w);
	}
	return ret;
}

static int claim(struct gud_device *d, libusb_device *dev)
{
	int ret = libusb_open(dev, &d->handle);

	if (ret)
		return gud_errno(ret);
	/* A kernel driver bound to the interface (the Linux gud driver) is detached, and back on
	 * close. */
	libusb_set_auto_detach_kernel_driver(d->handle, 1);
	ret = libusb_claim_interface(d->handle, d->iface);
	if (ret) {
		say(d, LOG_LEVEL_WARN, "gud backend: %u.%u: cannot claim interface %u: %s", d->bus,
		    d->addr, d->iface, libusb_error_name(ret));
		libusb_close(d->handle);
		d->handle = NULL;
		return gud_errno(ret);
	}
	return 0;
}

static int try_device(struct gud_device *d, libusb_device *dev, const struct gud_spec *w)
{
	struct libusb_device_descriptor dd;
	int ret;

	d->bus = libusb_get_bus_number(dev);
	d->addr = libusb_get_device_address(dev);
	if (libusb_get_device_descriptor(dev, &dd) || !find_interface(dev, d))
		return -ENODEV;
	d->vid = dd.idVendor;
	d->pid = dd.idProduct;
	ret = claim(d, dev);
	if (ret == 0)
		ret = probe(d, w);
	if (ret && d->handle) {
		libusb_release_interface(d->handle, d->iface);
		libusb_close(d->handle);
		d->handle = NULL;
	}
	return ret;
}

int gud_device_open(struct gud_device *d, libusb_context *ctx, const struct gud_spec *want,
		    uint16_t only_vid, uint16_t only_pid, bool quiet)
{
	libusb_device **list;
	ssize_t n = libusb_get_device_list(ctx, &list);
	int ret = -ENODEV;

	d->handle = NULL;
	d->quiet = quiet;
	for (ssize_t i = 0; n > 0 && i < n && ret; i++) {
		if (!wanted(list[i], want, only_vid, only_pid))
			continue;
		ret = try_device(d, list[i], want);
		if (ret)
			say(d, LOG_LEVEL_WARN, "gud backend: %u.%u is no usable GUD display: %s",
			    d->bus, d->addr, strerror(-ret));
	}
	if (n >= 0) /* an empty list is allocated too */
		libusb_free_device_list(list, 1);
	if (ret == -ENODEV)
		say(d, LOG_LEVEL_ERROR, "gud backend: no GUD display found");
	d->quiet = false;
	return ret;
}

void gud_device_close(struct gud_device *d, bool disable)
{
	if (!d->handle)
		return;
	if (disable) {
		set_u8(d, GUD_REQ_SET_DISPLAY_ENABLE, 0);
		set_u8(d, GUD_REQ_SET_CONTROLLER_ENABLE, 0);
	}
	libusb_release_interface(d->handle, d->iface);
	libusb_close(d->handle);
	d->handle = NULL;
}

/* SET_STATE_CHECK with the mode, format, connector and (when it has one) the backlight. */
static int state_check(struct gud_device *d)
{
	struct {
		struct gud_state s;
		struct gud_property p;
	} __attribute__((packed)) st = {
		.s = {d->mode, d->format, d->connector},
		.p = {GUD_PROPERTY_BACKLIGHT_BRIGHTNESS, d->brightness},
	};

	return set(d, GUD_REQ_SET_STATE_CHECK, &st,
		   (uint16_t)(sizeof(st.s) + (d->has_backlight ? sizeof(st.p) : 0)));
}

int gud_device_enable(struct gud_device *d, bool display_on)
{
	int ret = state_check(d);

	if (ret == 0)
		ret = set_u8(d, GUD_REQ_SET_CONTROLLER_ENABLE, 1);
	if (ret == 0)
		ret = set(d, GUD_REQ_SET_STATE_COMMIT, NULL, 0);
	if (ret == 0)
		ret = set_u8(d, GUD_REQ_SET_DISPLAY_ENABLE, display_on);
	return ret;
}

int gud_device_display(struct gud_device *d, bool on)
{
	return set_u8(d, GUD_REQ_SET_DISPLAY_ENABLE, on);
}

int gud_device_set_brightness(struct gud_device *d, unsigned percent)
{
	unsigned old = d->brightness;
	int ret;

	if (!d->has_backlight)
		return -ENOTSUP;
	d->brightness = percent > 100 ? 100 : percent;
	ret = state_check(d);
	if (ret == 0)
		ret = set(d, GUD_REQ_SET_STATE_COMMIT, NULL, 0);
	if (ret)
		d->brightness = old;
	return ret;
}
