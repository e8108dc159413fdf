/* SPDX-License-Identifier: MIT */
/*
 * The panel's command-line words, pure (no chip is opened):
 *
 *   --gpio-backlight CHIP:LINE[:active-low]
 *   --gpio-reset     CHIP:LINE[:active-low][:MS]
 *   --gpio-button    NAME=CHIP:LINE[:active-low]
 *
 * CHIP is a gpiochip name (gpiochip0), a path (/dev/gpiochip0) or a label,
 * LINE a number (0 .. 65535) or a line name; neither may hold ':'. NAME is
 * 1 .. 15 of [A-Za-z0-9_-]. MS is the reset pulse, 1 .. 1000 ms. A bad
 * word gives -EINVAL and, in *why, a static text saying what is wrong.
 */
#ifndef GPIO_SPEC_H
#define GPIO_SPEC_H

#include <stdbool.h>
#include <stdint.h>

#define GPIO_SPEC_TEXT 64   /* bytes of a chip's or a line's text, NUL included */
#define GPIO_BUTTON_NAME 16 /* bytes of a button's name, NUL included */
#define GPIO_RESET_DEFAULT_MS 10u
#define GPIO_RESET_MAX_MS 1000u

struct gpio_spec {
	char chip[GPIO_SPEC_TEXT];
	char line[GPIO_SPEC_TEXT]; /* digits: the line's offset; else its name */
	bool active_low;	   /* the line is active (on, pressed) when low */
};

struct gpio_button_spec {
	char name[GPIO_BUTTON_NAME];
	struct gpio_spec line;
};

/*
 * CHIP:LINE[:active-low], and when ms is not NULL an optional :MS after
 * it (*ms: GPIO_RESET_DEFAULT_MS when absent).
 */
int gpio_spec_parse(const char *arg, struct gpio_spec *s, uint32_t *ms, const char **why);

/* NAME=CHIP:LINE[:active-low]. */
int gpio_spec_parse_button(const char *arg, struct gpio_button_spec *b, const char **why);

/* Whether the line is given by its offset (all digits); *offset then holds it. */
bool gpio_spec_offset(const struct gpio_spec *s, unsigned *offset);

#endif
