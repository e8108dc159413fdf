/* SPDX-License-Identifier: MIT */
/* Reset, backlight, buttons and power of the panel around the display (panel.h). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "panel.h"
#include "sysfs_backlight.h"

#define NS_PER_MS 1000000u
/*
 * Kernels before 5.7 stamp edges with CLOCK_REALTIME: a stamp this far
 * from the time it is read is replaced by that time.
 */
#define EDGE_SKEW_MAX_NS (10ull * 1000000000u)

struct button {
	struct gpio_line *line;
	char name[GPIO_BUTTON_NAME];
	bool stable;	   /* the state last reported (or found at start) */
	bool level;	   /* the value after the last edge */
	bool bouncing;	   /* edges have come since stable was settled */
	uint64_t first_ns; /* the burst's first edge */
	uint64_t last_ns;  /* its latest edge */
};

struct panel {
	struct panel_env env;
	const struct gpio_ops *gpio;
	struct gpio_line *backlight, *reset;
	uint32_t reset_ms;
	struct button buttons[PANEL_MAX_BUTTONS];
	unsigned nbuttons;
	uint64_t debounce_ns, idle_ns;
	bool has_sysfs;
	struct sysfs_backlight sysfs;
	uint32_t value;	  /* the sysfs brightness wanted while lit */
	unsigned percent; /* what the backend's set_brightness hook was last given */
	const struct backend_impl *impl;
	struct backend *backend;
	bool lit;	   /* the backlight is on */
	bool light_wanted; /* to be lit with the next frame on screen */
	bool blanked, idle_blanked;
	bool shown;		/* a frame has been on screen: the idle timeout runs from then */
	uint64_t last_activity; /* a frame on screen or a press, for the idle timeout */
};

bool panel_config_uses_gpio(const struct panel_config *cfg)
{
	return cfg->has_backlight || cfg->has_reset || cfg->nbuttons > 0;
}

static void send_power(struct panel *p, uint32_t reason)
{
	struct proto_power pw = panel_power(p, reason);

	if (p->env.listener.power)
		p->env.listener.power(p->env.listener.data, &pw);
}

/* GPIO line and sysfs backlight on or off (a failure is logged and the rest goes on). */
static void light(struct panel *p, bool on)
{
	if (p->has_sysfs) {
		if (sysfs_backlight_power(&p->sysfs, on) == -ENOENT)
			sysfs_backlight_set(&p->sysfs, on ? p->value : 0);
		else if (on)
			sysfs_backlight_set(&p->sysfs, p->value);
	}
	if (p->backlight)
		p->gpio->set(p->backlight, on);
	p->lit = on;
}

static int open_sysfs(struct panel *p, const char *name)
{
	int ret = sysfs_backlight_open(&p->sysfs, name);

	if (ret < 0)
		return ret;
	p->has_sysfs = true;
	if (sysfs_backlight_get(&p->sysfs, &p->value) < 0 || p->value == 0)
		p->value = p->sysfs.max; /* found off: "on" must show something */
	return 0;
}

static int open_buttons(struct panel *p, const struct panel_config *cfg)
{
	for (unsigned i = 0; i < cfg->nbuttons; i++) {
		struct button *b = &p->buttons[i];
		int v;

		b->line = p->gpio->open_input(&cfg->buttons[i].line, PANEL_CONSUMER);
		if (!b->line)
			return -ENODEV;
		p->nbuttons = i + 1;
		memcpy(b->name, cfg->buttons[i].name, sizeof(b->name));
		v = p->gpio->get(b->line);
		b->stable = b->level = v > 0;
	}
	return 0;
}

static int open_lines(struct panel *p, const struct panel_config *cfg)
{
	if (!panel_config_uses_gpio(cfg))
		return 0;
	if (!p->gpio) {
		log_error("gpio: this rasterd was built without libgpiod (install libgpiod-dev "
			  "and build it again)");
		return -ENOTSUP;
	}
	if (cfg->has_reset) {
		p->reset = p->gpio->open_output(&cfg->reset, false, PANEL_CONSUMER);
		if (!p->reset)
			return -ENODEV;
	}
	if (cfg->has_backlight) {
		p->backlight = p->gpio->open_output(&cfg->backlight, false, PANEL_CONSUMER);
		if (!p->backlight)
			return -ENODEV;
	}
	return open_buttons(p, cfg);
}

struct panel *panel_create(const struct panel_config *cfg, const struct panel_env *env)
{
	struct panel *p = calloc(1, sizeof(*p));

	if (!p)
		return NULL;
	p->env = *env;
	p->gpio = env->gpio;
	p->sysfs.brightness_fd = p->sysfs.power_fd = -1;
	p->reset_ms = cfg->reset_ms ? cfg->reset_ms : GPIO_RESET_DEFAULT_MS;
	p->debounce_ns = (uint64_t)cfg->debounce_ms * NS_PER_MS;
	p->idle_ns = (uint64_t)cfg->idle_timeout_s * 1000u * NS_PER_MS;
	p->percent = 100;
	p->light_wanted = true;
	if (open_lines(p, cfg) < 0 || (cfg->sysfs && open_sysfs(p, cfg->sysfs) < 0)) {
		panel_destroy(p);
		return NULL;
	}
	light(p, false);
	return p;
}

void panel_destroy(struct panel *p)
{
	if (!p)
		return;
	light(p, false);
	for (unsigned i = 0; i < p->nbuttons; i++)
		p->gpio->close(p->buttons[i].line);
	if (p->gpio) {
		p->gpio->close(p->backlight);
		p->gpio->close(p->reset);
	}
	sysfs_backlight_close(&p->sysfs);
	free(p);
}

struct backend *panel_open_display(struct panel *p, const struct backend_impl *impl,
				   const char *args, const struct backend_listener *l)
{
	if (p->reset) {
		p->gpio->set(p->reset, true);
		p->env.sleep_ns((uint64_t)p->reset_ms * NS_PER_MS);
		p->gpio->set(p->reset, false);
		p->env.sleep_ns((uint64_t)PANEL_RESET_SETTLE_MS * NS_PER_MS);
	}
	p->impl = impl;
	p->backend = impl->create(args, l);
	return p->backend;
}

struct proto_power panel_power(const struct panel *p, uint32_t reason)
{
	struct proto_power pw = {p->blanked, PROTO_BRIGHTNESS_NONE, reason, 0};

	if (p->has_sysfs)
		pw.brightness = sysfs_backlight_to_percent(p->sysfs.max, p->value);
	else if (p->impl && p->impl->set_brightness)
		pw.brightness = p->percent;
	return pw;
}

static bool can_blank(const struct panel *p)
{
	return p->backlight || p->has_sysfs || (p->impl && p->impl->blank);
}

/* Blank or unblank for reason; what fails is logged, the rest is done. */
static void set_blanked(struct panel *p, bool blank, uint32_t reason, uint64_t now)
{
	if (blank) {
		light(p, false);
		p->light_wanted = false;
		if (p->impl && p->impl->blank)
			p->impl->blank(p->backend, true);
	} else {
		if (p->impl && p->impl->blank)
			p->impl->blank(p->backend, false);
		p->light_wanted = true;
		p->last_activity = now;
		if (p->env.listener.redraw)
			p->env.listener.redraw(p->env.listener.data);
	}
	p->blanked = blank;
	p->idle_blanked = blank && reason == PROTO_POWER_IDLE;
	send_power(p, reason);
}

int panel_blank(struct panel *p, bool blank, uint64_t now)
{
	if (!can_blank(p))
		return -ENOTSUP;
	set_blanked(p, blank, PROTO_POWER_REQUEST, now);
	return 0;
}

int panel_set_brightness(struct panel *p, unsigned percent)
{
	int ret = 0;

	if (p->has_sysfs) {
		p->value = sysfs_backlight_from_percent(p->sysfs.max, percent);
		/* without bl_power, a dark backlight is brightness 0 until it is lit again */
		if (p->lit || p->sysfs.power_fd >= 0)
			ret = sysfs_backlight_set(&p->sysfs, p->value);
	} else if (p->impl && p->impl->set_brightness) {
		ret = p->impl->set_brightness(p->backend, percent);
		if (ret == 0)
			p->percent = percent;
	} else {
		return -ENOTSUP;
	}
	if (ret == 0)
		send_power(p, PROTO_POWER_REQUEST);
	return ret;
}

/* A frame or a press at now: the idle timeout starts again, an idle display wakes. */
static void activity(struct panel *p, uint64_t now)
{
	p->shown = true;
	p->last_activity = now;
	if (p->idle_blanked)
		set_blanked(p, false, PROTO_POWER_WAKE, now);
}

void panel_presented(struct panel *p, uint64_t now)
{
	activity(p, now);
	if (p->light_wanted && !p->blanked) {
		light(p, true);
		p->light_wanted = false;
	}
}

unsigned panel_nbuttons(const struct panel *p)
{
	return p->nbuttons;
}

int panel_button_fd(const struct panel *p, unsigned i)
{
	return p->gpio->fd(p->buttons[i].line);
}

static void edge(struct button *b, bool active, uint64_t t)
{
	if (!b->bouncing) {
		b->bouncing = true;
		b->first_ns = t;
	}
	b->level = active;
	b->last_ns = t;
}

void panel_button_ready(struct panel *p, unsigned i, uint64_t now)
{
	struct button *b = &p->buttons[i];
	uint64_t t;
	bool active;
	int ret;

	while ((ret = p->gpio->read_event(b->line, &active, &t)) > 0) {
		if (t > now + EDGE_SKEW_MAX_NS || t + EDGE_SKEW_MAX_NS < now)
			t = now;
		edge(b, active, t);
	}
	if (ret < 0)
		log_warn("gpio: button %s: reading its edges: %s", b->name, strerror(-ret));
}

static void report(struct panel *p, unsigned i)
{
	struct button *b = &p->buttons[i];
	struct proto_input in = {i, b->stable, b->first_ns, {0}};

	memcpy(in.name, b->name, sizeof(in.name));
	if (p->env.listener.input)
		p->env.listener.input(p->env.listener.data, &in);
	if (b->stable)
		activity(p, b->first_ns);
}

static bool idle_runs(const struct panel *p)
{
	return p->idle_ns && p->shown && !p->blanked;
}

uint64_t panel_deadline(const struct panel *p)
{
	uint64_t next = UINT64_MAX;

	for (unsigned i = 0; i < p->nbuttons; i++) {
		const struct button *b = &p->buttons[i];

		if (b->bouncing && b->last_ns + p->debounce_ns < next)
			next = b->last_ns + p->debounce_ns;
	}
	if (idle_runs(p) && p->last_activity + p->idle_ns < next)
		next = p->last_activity + p->idle_ns;
	return next;
}

void panel_tick(struct panel *p, uint64_t now)
{
	for (unsigned i = 0; i < p->nbuttons; i++) {
		struct button *b = &p->buttons[i];

		int v;

		if (!b->bouncing || b->last_ns + p->debounce_ns > now)
			continue;
		b->bouncing = false;
		/* the line's value now, should the kernel have dropped edges (its queue holds 16)
		 */
		v = p->gpio->get(b->line);
		if (v >= 0)
			b->level = v;
		if (b->level != b->stable) {
			b->stable = b->level;
			report(p, i);
		}
	}
	if (idle_runs(p) && p->last_activity + p->idle_ns <= now)
		set_blanked(p, true, PROTO_POWER_IDLE, now);
}
