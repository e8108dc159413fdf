/* SPDX-License-Identifier: MIT */
/*
 * GPIO lines as the panel uses them, behind a table of functions so that
 * the panel's logic does not know the library: an output driven to a
 * value, an input whose edges wake the event loop. gpio.c is the only
 * file that calls libgpiod (the 1.6 API); a port to libgpiod 2 is that
 * file alone, and the tests put a fake table in its place.
 *
 * Values are logical: true is active (backlight on, reset asserted,
 * button pressed), the line's level inverted when its spec says
 * active-low. Failures are logged naming the chip and the line
 * ("gpiochip0 line 17: busy (held by 'foo')", "no chip 'gpiochip9'").
 * A line is owned by whoever opened it and released by close, which
 * leaves an output at the value last set.
 */
#ifndef GPIO_H
#define GPIO_H

#include <stdbool.h>
#include <stdint.h>

#include "gpio_spec.h"

struct gpio_line;

struct gpio_ops {
	/* Request the line as an output at value, for consumer: NULL on failure (logged). */
	struct gpio_line *(*open_output)(const struct gpio_spec *s, bool value,
					 const char *consumer);
	/* Drive an output line: 0 or -errno (logged). */
	int (*set)(struct gpio_line *l, bool value);
	/* Request the line as an input reporting both edges: NULL on failure (logged). */
	struct gpio_line *(*open_input)(const struct gpio_spec *s, const char *consumer);
	/* An input's value now: 0, 1, or -errno. */
	int (*get)(struct gpio_line *l);
	/* The descriptor that is readable while an input has edges to read. */
	int (*fd)(const struct gpio_line *l);
	/*
	 * One edge of an input: 1 with its new value in *active and the
	 * kernel's CLOCK_MONOTONIC time of it in *time_ns, 0 when none
	 * waits, or -errno.
	 */
	int (*read_event)(struct gpio_line *l, bool *active, uint64_t *time_ns);
	void (*close)(struct gpio_line *l); /* NULL-safe */
};

/* The table over libgpiod, in builds that have it (HAVE_GPIOD). */
extern const struct gpio_ops gpio_libgpiod;

#endif
