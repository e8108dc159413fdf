/* SPDX-License-Identifier: MIT */
/* A fake GUD display behind umockdev's usbfs emulation (see fake_gud.h). */
#include <errno.h>
#include <linux/ioctl.h>
#include <linux/usbdevice_fs.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <lz4.h>

#include "fake_gud.h"

#define EP_OUT 0x03 /* not 1: the host must read it from the descriptors */
#define SETUP 8

/* A submitted URB until it is reaped: umockdev's copies of it and its buffer. */
struct urb {
	UMockdevIoctlData *urb, *buf;
	int status, actual;
	uint8_t in[GUD_MODES_MAX * sizeof(struct gud_display_mode)]; /* IN data */
	size_t in_len;
};

struct fake_gud {
	GMutex lock;
	UMockdevTestbed *tb;
	UMockdevIoctlBase *handler;
	struct fake_gud_model m;
	char devnode[64];
	bool present;
	unsigned faults[FAKE_FAULTS];
	GQueue done;	/* struct urb, ready to be reaped */
	GList *held;	/* struct urb, never completed until discarded */
	uint8_t status; /* of the last SET */
	/* The state a STATE_CHECK proposed, and the one committed. */
	struct gud_state proposed, state;
	unsigned proposed_brightness;
	uint8_t *fb;
	size_t fb_size;
	/* The SET_BUFFER waiting for its bulk bytes, and those received so far. */
	bool pending;
	struct gud_set_buffer req;
	uint8_t *rx;
	size_t rx_len, rx_cap;
	struct fake_gud_stats st;
};

static void urb_free(struct urb *u)
{
	g_object_unref(u->urb);
	g_object_unref(u->buf);
	free(u);
}

static bool offers_format(const struct fake_gud *f, uint8_t format)
{
	for (size_t i = 0; i < f->m.nformats; i++) {
		if (f->m.formats[i] == format)
			return true;
	}
	return false;
}

static bool offers_mode(const struct fake_gud *f, const struct gud_display_mode *mode)
{
	for (size_t i = 0; i < f->m.nmodes; i++) {
		if (memcmp(&f->m.modes[i], mode, sizeof(*mode)) == 0)
			return true;
	}
	return false;
}

/* An IN request's answer into u->in; false: not one this device has (a stall). */
static bool answer_in(struct fake_gud *f, uint8_t req, uint16_t value, struct urb *u)
{
	struct gud_display_descriptor d = {
		GUD_DISPLAY_MAGIC,
		GUD_DISPLAY_VERSION,
		f->m.flags,
		f->m.compression,
		f->m.max_buffer_size,
		1,
		4096,
		1,
		4096,
	};
	struct gud_property bl = {GUD_PROPERTY_BACKLIGHT_BRIGHTNESS, f->st.brightness};
	struct gud_connector c = {GUD_CONNECTOR_PANEL, 0};
	uint8_t connected = GUD_CONNECTOR_STATUS_CONNECTED, busy = GUD_STATUS_BUSY;
	const void *src = NULL;
	size_t len = 0;

	switch (req) {
	case GUD_REQ_GET_STATUS:
		f->st.status_requests++;
		src = f->faults[FAKE_STATUS_BUSY] ? &busy : &f->status, len = 1;
		if (f->faults[FAKE_STATUS_BUSY])
			f->faults[FAKE_STATUS_BUSY]--;
		break;
	case GUD_REQ_GET_DESCRIPTOR:
		src = &d, len = sizeof(d);
		break;
	case GUD_REQ_GET_FORMATS:
		src = f->m.formats, len = f->m.nformats;
		break;
	case GUD_REQ_GET_PROPERTIES:
		src = &bl, len = f->m.backlight ? sizeof(bl) : 0;
		break;
	case GUD_REQ_GET_CONNECTORS:
		src = &c, len = sizeof(c);
		break;
	case GUD_REQ_GET_CONNECTOR_STATUS:
		src = &connected, len = value == 0;
		break;
	case GUD_REQ_GET_CONNECTOR_MODES:
		src = f->m.modes, len = value == 0 ? f->m.nmodes * sizeof(f->m.modes[0]) : 0;
		break;
	default:
		return false;
	}
	memcpy(u->in, src, len);
	u->in_len = len;
	return true;
}

static uint8_t check_state(struct fake_gud *f, const uint8_t *data, size_t len)
{
	struct gud_state s;
	unsigned brightness = f->st.brightness;

	if (len < sizeof(s) || (len - sizeof(s)) % sizeof(struct gud_property))
		return GUD_STATUS_PROTOCOL_ERROR;
	memcpy(&s, data, sizeof(s));
	for (size_t off = sizeof(s); off < len; off += sizeof(struct gud_property)) {
		struct gud_property p;

		memcpy(&p, data + off, sizeof(p));
		if (p.prop != GUD_PROPERTY_BACKLIGHT_BRIGHTNESS || !f->m.backlight || p.val > 100)
			return GUD_STATUS_INVALID_PARAMETER;
		brightness = (unsigned)p.val;
	}
	if (!offers_mode(f, &s.mode) || !offers_format(f, s.format) || s.connector != 0)
		return GUD_STATUS_INVALID_PARAMETER;
	f->proposed = s;
	f->proposed_brightness = brightness;
	return GUD_STATUS_OK;
}

static void commit(struct fake_gud *f)
{
	size_t size = gud_format_pitch(f->proposed.format, f->proposed.mode.hdisplay) *
		      f->proposed.mode.vdisplay;

	if (!f->st.committed || memcmp(&f->state, &f->proposed, sizeof(f->state))) {
		free(f->fb);
		f->fb = calloc(1, size);
		f->fb_size = size;
	}
	f->state = f->proposed;
	f->st.committed = true;
	f->st.brightness = f->proposed_brightness;
	f->st.format = f->state.format;
	f->st.width = f->state.mode.hdisplay;
	f->st.height = f->state.mode.vdisplay;
}

static uint8_t check_buffer(struct fake_gud *f, const struct gud_set_buffer *r)
{
	size_t pitch = gud_format_pitch(f->state.format, r->width);

	if (!f->st.committed || !r->width || !r->height ||
	    (uint64_t)r->x + r->width > f->state.mode.hdisplay ||
	    (uint64_t)r->y + r->height > f->state.mode.vdisplay ||
	    r->x % gud_format_block(f->state.format) || r->length != pitch * r->height ||
	    (f->m.max_buffer_size && r->length > f->m.max_buffer_size) ||
	    (r->compression &&
	     (r->compression != GUD_COMPRESSION_LZ4 || !(f->m.compression & GUD_COMPRESSION_LZ4) ||
	      r->compressed_length > r->length)))
		return GUD_STATUS_INVALID_PARAMETER;
	return GUD_STATUS_OK;
}

static uint8_t set_buffer(struct fake_gud *f, const uint8_t *data, size_t len)
{
	struct gud_set_buffer r;
	uint8_t s;

	f->st.set_buffers++;
	f->pending = false;
	if (len != sizeof(r))
		return GUD_STATUS_PROTOCOL_ERROR;
	memcpy(&r, data, sizeof(r));
	s = check_buffer(f, &r);
	if (s == GUD_STATUS_OK && f->faults[FAKE_STATUS_ERROR]) {
		f->faults[FAKE_STATUS_ERROR]--;
		s = GUD_STATUS_ERROR;
	}
	if (s == GUD_STATUS_OK) {
		f->req = r;
		f->pending = true;
		f->rx_len = 0;
	}
	return s;
}

/* An OUT request; false: a stall. */
static bool take_out(struct fake_gud *f, uint8_t req, const uint8_t *data, size_t len)
{
	uint8_t s = GUD_STATUS_OK;

	switch (req) {
	case GUD_REQ_SET_BUFFER:
		s = set_buffer(f, data, len);
		break;
	case GUD_REQ_SET_STATE_CHECK:
		s = check_state(f, data, len);
		break;
	case GUD_REQ_SET_STATE_COMMIT:
		if (f->proposed.format)
			commit(f);
		else
			s = GUD_STATUS_PROTOCOL_ERROR;
		break;
	case GUD_REQ_SET_CONTROLLER_ENABLE:
	case GUD_REQ_SET_DISPLAY_ENABLE:
		if (len != 1 || data[0] > 1) {
			s = GUD_STATUS_INVALID_PARAMETER;
			break;
		}
		if (req == GUD_REQ_SET_CONTROLLER_ENABLE)
			f->st.controller_on = data[0];
		else
			f->st.display_on = data[0];
		break;
	default:
		s = GUD_STATUS_REQUEST_NOT_SUPPORTED;
	}
	f->status = s;
	/* Without STATUS_ON_SET, a device can only say no by stalling. */
	return s == GUD_STATUS_OK || (f->m.flags & GUD_DISPLAY_FLAG_STATUS_ON_SET);
}

static void control(struct fake_gud *f, struct urb *u, const uint8_t *buf, int len)
{
	uint8_t type = buf[0], req = buf[1];
	uint16_t value = (uint16_t)(buf[2] | buf[3] << 8), index = (uint16_t)(buf[4] | buf[5] << 8);
	uint16_t wlen = (uint16_t)(buf[6] | buf[7] << 8);
	bool ok = false;

	if (len < SETUP + wlen || index != 0) {
		u->status = -EPIPE;
		return;
	}
	if (type == GUD_REQTYPE_IN) {
		ok = answer_in(f, req, value, u);
		if (u->in_len > wlen)
			u->in_len = wlen;
		u->actual = (int)u->in_len;
	} else if (type == GUD_REQTYPE_OUT) {
		ok = take_out(f, req, buf + SETUP, wlen);
		u->actual = wlen;
	}
	if (!ok) {
		u->status = -EPIPE;
		u->actual = 0;
	}
}

/* Paint the decoded rectangle into the framebuffer. */
static void paint(struct fake_gud *f, const uint8_t *px)
{
	uint8_t format = f->state.format;
	unsigned bits = gud_format_bits(format);
	size_t pitch = gud_format_pitch(format, f->state.mode.hdisplay);
	size_t rpitch = gud_format_pitch(format, f->req.width);

	for (uint32_t y = 0; y < f->req.height; y++) {
		uint8_t *row = f->fb + (size_t)(f->req.y + y) * pitch;
		const uint8_t *src = px + y * rpitch;

		if (bits >= 8) {
			memcpy(row + (size_t)f->req.x * bits / 8, src, rpitch);
			continue;
		}
		for (uint32_t x = 0; x < f->req.width; x++) {
			unsigned per = 8 / bits, mask = (1u << bits) - 1;
			unsigned v = src[x / per] >> ((per - 1 - x % per) * bits) & mask;
			uint32_t at = f->req.x + x;
			unsigned shift = (per - 1 - at % per) * bits;

			row[at / per] = (uint8_t)((row[at / per] & ~(mask << shift)) | v << shift);
		}
	}
}

/* Bulk bytes for the pending SET_BUFFER; the rectangle is painted once they are all here. */
static void receive(struct fake_gud *f, const uint8_t *data, size_t len)
{
	size_t want = f->req.compression ? f->req.compressed_length : f->req.length;

	if (!f->pending)
		return;
	if (f->rx_len + len > f->rx_cap) {
		f->rx_cap = f->rx_len + len;
		f->rx = realloc(f->rx, f->rx_cap);
	}
	memcpy(f->rx + f->rx_len, data, len);
	f->rx_len += len;
	if (f->rx_len < want)
		return;
	f->pending = false;
	if (!f->req.compression) {
		paint(f, f->rx);
		return;
	}
	uint8_t *px = malloc(f->req.length);
	int n = LZ4_decompress_safe((const char *)f->rx, (char *)px, (int)want, (int)f->req.length);

	f->st.lz4_bands++;
	if (n == (int)f->req.length)
		paint(f, px);
	else
		f->status = GUD_STATUS_INVALID_PARAMETER;
	free(px);
}

/* A bulk OUT: taken, or a fault. Returns false when the URB is held. */
static bool bulk(struct fake_gud *f, struct urb *u, const uint8_t *buf, int len)
{
	f->st.bulks++;
	if (f->faults[FAKE_HOLD_BULK]) {
		f->faults[FAKE_HOLD_BULK]--;
		return false;
	}
	if (f->faults[FAKE_STALL_BULK]) {
		f->faults[FAKE_STALL_BULK]--;
		f->pending = false;
		u->status = -EPIPE;
		return true;
	}
	if (f->faults[FAKE_VANISH_BULK]) {
		f->faults[FAKE_VANISH_BULK]--;
		f->present = false;
		u->status = -ESHUTDOWN;
		return true;
	}
	if (f->faults[FAKE_SHORT_WRITE]) {
		f->faults[FAKE_SHORT_WRITE]--;
		len /= 2;
	}
	receive(f, buf, (size_t)len);
	f->st.bulk_bytes += (uint64_t)len;
	u->actual = len;
	return true;
}

static void complete_errno(UMockdevIoctlClient *client, int err)
{
	umockdev_ioctl_client_complete(client, err ? -1 : 0, err);
}

static void submit(struct fake_gud *f, UMockdevIoctlClient *client, UMockdevIoctlData *arg)
{
	struct urb *u = calloc(1, sizeof(*u));
	struct usbdevfs_urb *urb;

	u->urb = umockdev_ioctl_data_resolve(arg, 0, sizeof(struct usbdevfs_urb), NULL);
	urb = (struct usbdevfs_urb *)u->urb->data;
	u->buf = umockdev_ioctl_data_resolve(u->urb, G_STRUCT_OFFSET(struct usbdevfs_urb, buffer),
					     (gsize)urb->buffer_length, NULL);
	if (urb->type == USBDEVFS_URB_TYPE_CONTROL && urb->buffer_length >= SETUP) {
		control(f, u, u->buf->data, urb->buffer_length);
	} else if (urb->type == USBDEVFS_URB_TYPE_BULK && urb->endpoint == EP_OUT) {
		if (!bulk(f, u, u->buf->data, urb->buffer_length)) {
			f->held = g_list_append(f->held, u);
			complete_errno(client, 0);
			return;
		}
	} else {
		u->status = -EPIPE;
	}
	g_queue_push_tail(&f->done, u);
	complete_errno(client, 0);
}

static void reap(struct fake_gud *f, UMockdevIoctlClient *client, UMockdevIoctlData *arg)
{
	struct urb *u = g_queue_pop_head(&f->done);
	struct usbdevfs_urb *urb;
	UMockdevIoctlData *ptr;

	if (!u) {
		complete_errno(client, f->present ? EAGAIN : ENODEV);
		return;
	}
	urb = (struct usbdevfs_urb *)u->urb->data;
	urb->status = u->status;
	urb->actual_length = u->actual;
	if (u->in_len) {
		memcpy(u->buf->data + SETUP, u->in, u->in_len);
		memcpy((uint8_t *)urb->buffer + SETUP, u->in, u->in_len);
	}
	ptr = umockdev_ioctl_data_resolve(arg, 0, sizeof(void *), NULL);
	umockdev_ioctl_data_set_ptr(ptr, 0, u->urb);
	complete_errno(client, 0);
	g_object_unref(ptr);
	urb_free(u);
}

static void discard(struct fake_gud *f, UMockdevIoctlClient *client, UMockdevIoctlData *arg)
{
	gulong addr = (gulong) * (void **)arg->data;

	for (GList *l = f->held; l; l = l->next) {
		struct urb *u = l->data;

		if (u->urb->client_addr == addr) {
			f->held = g_list_delete_link(f->held, l);
			u->status = -ENOENT;
			g_queue_push_tail(&f->done, u);
			f->st.discards++;
			complete_errno(client, 0);
			return;
		}
	}
	complete_errno(client, EINVAL);
}

/* GETDRIVER, DISCONNECT_CLAIM, IOCTL(DISCONNECT/CONNECT): a bound kernel driver, detached. */
static void driver(struct fake_gud *f, UMockdevIoctlClient *client, unsigned long request,
		   UMockdevIoctlData *arg)
{
	if (request == USBDEVFS_GETDRIVER) {
		UMockdevIoctlData *d = umockdev_ioctl_data_resolve(
			arg, 0, sizeof(struct usbdevfs_getdriver), NULL);

		if (f->m.kernel_driver && !f->st.detached)
			strcpy(((struct usbdevfs_getdriver *)d->data)->driver, "gud");
		complete_errno(client, f->m.kernel_driver && !f->st.detached ? 0 : ENODATA);
		g_object_unref(d);
		return;
	}
	if (request == USBDEVFS_DISCONNECT_CLAIM && f->m.kernel_driver)
		f->st.detached = true;
	complete_errno(client, 0);
}

static gboolean on_ioctl(UMockdevIoctlBase *handler, UMockdevIoctlClient *client, gpointer data)
{
	struct fake_gud *f = data;
	unsigned long request = umockdev_ioctl_client_get_request(client);
	UMockdevIoctlData *arg = umockdev_ioctl_client_get_arg(client);
	bool current = strcmp(umockdev_ioctl_client_get_devnode(client), f->devnode) == 0;

	(void)handler;
	g_mutex_lock(&f->lock);
	if (request == USBDEVFS_REAPURB || request == USBDEVFS_REAPURBNDELAY) {
		reap(f, client, arg);
	} else if (!f->present || !current) {
		complete_errno(client, ENODEV);
	} else if (request == USBDEVFS_SUBMITURB) {
		submit(f, client, arg);
	} else if (request == USBDEVFS_DISCARDURB) {
		discard(f, client, arg);
	} else if (request == USBDEVFS_GET_CAPABILITIES) {
		UMockdevIoctlData *d = umockdev_ioctl_data_resolve(arg, 0, sizeof(uint32_t), NULL);

		*(uint32_t *)d->data =
			USBDEVFS_CAP_BULK_CONTINUATION | USBDEVFS_CAP_NO_PACKET_SIZE_LIM |
			USBDEVFS_CAP_REAP_AFTER_DISCONNECT | USBDEVFS_CAP_ZERO_PACKET;
		complete_errno(client, 0);
		g_object_unref(d);
	} else if (request == USBDEVFS_GETDRIVER || request == USBDEVFS_DISCONNECT_CLAIM ||
		   request == USBDEVFS_IOCTL) {
		driver(f, client, request, arg);
	} else if (request == USBDEVFS_CLEAR_HALT) {
		f->st.clear_halts++;
		complete_errno(client, 0);
	} else if (request == USBDEVFS_CLAIMINTERFACE || request == USBDEVFS_RELEASEINTERFACE ||
		   request == USBDEVFS_RESETEP || request == USBDEVFS_SETINTERFACE ||
		   request == USBDEVFS_SETCONFIGURATION) {
		complete_errno(client, 0);
	} else {
		complete_errno(client, ENOTTY);
	}
	g_mutex_unlock(&f->lock);
	return TRUE;
}

static void hex(char *out, const uint8_t *b, size_t n)
{
	for (size_t i = 0; i < n; i++)
		sprintf(out + 2 * i, "%02x", b[i]);
}

/* The sysfs device at addr: descriptors (device, configuration, interface, bulk OUT). */
static bool add_device(struct fake_gud *f, unsigned addr)
{
	const uint8_t desc[] = {
		18,
		1,
		0x00,
		0x02,
		0,
		0,
		0,
		64,
		(uint8_t)f->m.vid,
		(uint8_t)(f->m.vid >> 8),
		(uint8_t)f->m.pid,
		(uint8_t)(f->m.pid >> 8),
		0x00,
		0x01,
		0,
		0,
		0,
		1,
		9,
		2,
		25,
		0,
		1,
		1,
		0,
		0x80,
		50,
		9,
		4,
		0,
		0,
		1,
		GUD_INTERFACE_CLASS,
		0,
		0,
		0,
		7,
		5,
		EP_OUT,
		2,
		0x00,
		0x02,
		0,
	};
	char hexdesc[2 * sizeof(desc) + 1], text[1024];

	hex(hexdesc, desc, sizeof(desc));
	snprintf(f->devnode, sizeof(f->devnode), "/dev/bus/usb/001/%03u", addr);
	snprintf(text, sizeof(text),
		 "P: /devices/usb1/1-1\nN: bus/usb/001/%03u\nE: SUBSYSTEM=usb\nE: DRIVER=usb\n"
		 "E: BUSNUM=001\nE: DEVNUM=%03u\nE: DEVNAME=/dev/bus/usb/001/%03u\n"
		 "E: DEVTYPE=usb_device\nA: bConfigurationValue=1\\n\nA: busnum=1\\n\n"
		 "A: devnum=%u\\n\nA: speed=480\\n\nH: descriptors=%s\n",
		 addr, addr, addr, addr, hexdesc);
	if (!umockdev_testbed_attach_ioctl(f->tb, f->devnode, f->handler, NULL))
		return false;
	g_mutex_lock(&f->lock);
	f->present = true;
	g_mutex_unlock(&f->lock);
	return umockdev_testbed_add_from_string(f->tb, text, NULL);
}

struct fake_gud *fake_gud_new(UMockdevTestbed *tb, const struct fake_gud_model *m, unsigned addr)
{
	struct fake_gud *f = calloc(1, sizeof(*f));

	if (!f)
		return NULL;
	g_mutex_init(&f->lock);
	g_queue_init(&f->done);
	f->tb = tb;
	f->m = *m;
	f->st.brightness = 50;
	f->handler = umockdev_ioctl_base_new();
	g_signal_connect(f->handler, "handle-ioctl", G_CALLBACK(on_ioctl), f);
	if (!add_device(f, addr)) {
		fake_gud_free(f);
		return NULL;
	}
	return f;
}

static void drop_urbs(struct fake_gud *f)
{
	struct urb *u;

	while ((u = g_queue_pop_head(&f->done)))
		urb_free(u);
	g_list_free_full(f->held, (GDestroyNotify)urb_free);
	f->held = NULL;
}

void fake_gud_free(struct fake_gud *f)
{
	if (!f)
		return;
	if (f->present)
		fake_gud_unplug(f);
	g_object_unref(f->handler);
	drop_urbs(f);
	g_mutex_clear(&f->lock);
	free(f->fb);
	free(f->rx);
	free(f);
}

void fake_gud_arm(struct fake_gud *f, enum fake_fault fault, unsigned count)
{
	g_mutex_lock(&f->lock);
	f->faults[fault] = count;
	g_mutex_unlock(&f->lock);
}

void fake_gud_unplug(struct fake_gud *f)
{
	g_mutex_lock(&f->lock);
	f->present = false;
	/* As usbfs does: what was in flight ends with -ESHUTDOWN, still to be reaped. */
	for (GList *l = f->held; l; l = l->next) {
		struct urb *u = l->data;

		u->status = -ESHUTDOWN;
		g_queue_push_tail(&f->done, u);
	}
	g_list_free(f->held);
	f->held = NULL;
	g_mutex_unlock(&f->lock);
	umockdev_testbed_remove_device(f->tb, "/sys/devices/usb1/1-1");
}

void fake_gud_replug(struct fake_gud *f, unsigned addr)
{
	g_mutex_lock(&f->lock);
	drop_urbs(f);
	f->st.committed = f->st.controller_on = f->st.display_on = f->st.detached = false;
	f->pending = false;
	memset(f->faults, 0, sizeof(f->faults));
	memset(&f->proposed, 0, sizeof(f->proposed));
	g_mutex_unlock(&f->lock);
	add_device(f, addr);
}

void fake_gud_stats(struct fake_gud *f, struct fake_gud_stats *out)
{
	g_mutex_lock(&f->lock);
	*out = f->st;
	g_mutex_unlock(&f->lock);
}

uint8_t *fake_gud_framebuffer(struct fake_gud *f, size_t *size)
{
	uint8_t *copy;

	g_mutex_lock(&f->lock);
	*size = f->fb_size;
	copy = malloc(f->fb_size ? f->fb_size : 1);
	if (copy && f->fb_size)
		memcpy(copy, f->fb, f->fb_size);
	g_mutex_unlock(&f->lock);
	return copy;
}
