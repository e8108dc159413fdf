/* SPDX-License-Identifier: MIT */
/*
 * The panel around the display: its reset line, its backlight (a GPIO
 * line, a sysfs backlight, or both), its buttons and its power.
 *
 * - Reset: panel_open_display() asserts the reset line for the spec's MS
 *   (10 by default), releases it, waits PANEL_RESET_SETTLE_MS (the 120 ms
 *   a MIPI DBI/DSI controller needs after a reset before it takes
 *   commands), and only then creates the backend. The line stays held,
 *   released, while the daemon runs.
 * - Backlight: off from the start; on once the first frame is on screen
 *   (panel_presented()), and after an unblank once the next frame is
 *   (the unblank asks for a whole frame to be presented); off on a blank
 *   and in panel_destroy() (the daemon's exit, SIGTERM included). "Off"
 *   is the GPIO line inactive and the sysfs bl_power 4 (FB_BLANK_POWERDOWN),
 *   or, for a sysfs backlight without bl_power, its brightness 0.
 * - Blank: backlight off first, then the backend's blank hook (DPMS,
 *   FBIOBLANK...), so that nothing half-off is lit; unblank: the
 *   backend's hook first, then the backlight with the next frame.
 * - Brightness: the sysfs backlight when there is one, else the
 *   backend's set_brightness hook; -ENOTSUP with neither.
 * - Buttons: debounced in software. An edge starts (or continues) a
 *   burst; once no edge has come for debounce ms the burst is over, and
 *   if the line's value then (read from the line, in case the kernel's
 *   queue of 16 edges overflowed) differs from the state last reported, the
 *   new state is reported with the time of the burst's first edge. A
 *   burst shorter than the debounce that ends where it began reports
 *   nothing; so does a press released within it.
 * - Idle timeout: no frame on screen and no button press reported for S
 *   seconds blanks (reason IDLE); the next frame on screen or press
 *   unblanks (reason WAKE; the press is reported too). A display blanked
 *   by a request stays blanked until a request unblanks it.
 *
 * Times are CLOCK_MONOTONIC nanoseconds given by the caller (the server,
 * or a test's fake clock); the panel never reads a clock and never
 * sleeps but for the reset pulse, through env->sleep_ns. The server arms
 * a timer for panel_deadline() and calls panel_tick() when it expires.
 * Owned by the server; it borrows the backend it opened.
 */
#ifndef PANEL_H
#define PANEL_H

#include <stdbool.h>
#include <stdint.h>

#include "backend.h"
#include "gpio.h"
#include "proto.h"

#define PANEL_MAX_BUTTONS 8
#define PANEL_RESET_SETTLE_MS 120u
#define PANEL_DEBOUNCE_DEFAULT_MS 20u
#define PANEL_DEBOUNCE_MAX_MS 1000u
#define PANEL_IDLE_MAX_S 86400u
/* The consumer name the lines are requested with (what gpioinfo shows). */
#define PANEL_CONSUMER "rasterd"

struct panel_config {
	bool has_backlight, has_reset;
	struct gpio_spec backlight, reset;
	uint32_t reset_ms;
	struct gpio_button_spec buttons[PANEL_MAX_BUTTONS];
	unsigned nbuttons;
	uint32_t debounce_ms;
	const char *sysfs;	 /* --backlight NAME|PATH, or NULL */
	uint32_t idle_timeout_s; /* 0: never */
};

/* Whether the config names any GPIO line (and so needs GPIO support). */
bool panel_config_uses_gpio(const struct panel_config *cfg);

/* What the panel tells its owner. */
struct panel_listener {
	void (*input)(void *data, const struct proto_input *in);
	void (*power)(void *data, const struct proto_power *p);
	void (*redraw)(void *data); /* present a whole frame soon */
	void *data;
};

struct panel_env {
	const struct gpio_ops *gpio;   /* NULL when not built: a config with lines fails */
	void (*sleep_ns)(uint64_t ns); /* the reset pulse's waits */
	struct panel_listener listener;
};

struct panel;

/* Open the lines and the sysfs backlight, all off: NULL on failure (logged). */
struct panel *panel_create(const struct panel_config *cfg, const struct panel_env *env);
/* Backlight off, lines released (NULL-safe); before the backend is destroyed. */
void panel_destroy(struct panel *p);

/* The reset pulse, then impl->create(args, l): the backend, or NULL. */
struct backend *panel_open_display(struct panel *p, const struct backend_impl *impl,
				   const char *args, const struct backend_listener *l);

/* A frame reached the screen at now. */
void panel_presented(struct panel *p, uint64_t now);

unsigned panel_nbuttons(const struct panel *p);
/* The descriptor readable while button i has edges to read. */
int panel_button_fd(const struct panel *p, unsigned i);
/* Read button i's edges (its descriptor was readable at now). */
void panel_button_ready(struct panel *p, unsigned i, uint64_t now);

/* The earliest time panel_tick() has work, UINT64_MAX when none. */
uint64_t panel_deadline(const struct panel *p);
/* Report settled buttons and blank an idle display, as of now. */
void panel_tick(struct panel *p, uint64_t now);

/* BLANK / UNBLANK asked by a client: 0, or -ENOTSUP when nothing can blank. */
int panel_blank(struct panel *p, bool blank, uint64_t now);
/* SET_BRIGHTNESS 0 .. 100: 0, -ENOTSUP without a dimmable backlight, -errno. */
int panel_set_brightness(struct panel *p, unsigned percent);

/* The display's state as POWER reports it, with reason. */
struct proto_power panel_power(const struct panel *p, uint32_t reason);

#endif
