/* SPDX-License-Identifier: MIT */
/*
 * GPIO lines through libgpiod 1.6 (gpio.h): the daemon's only calls into
 * it. Each line holds its own chip handle. An input's event descriptor is
 * made non-blocking, so that reading it in the event loop never waits.
 * libgpiod 1.6 reports edges of a line requested active-low as logical
 * ones (rising: became active), with the kernel's timestamp: CLOCK_MONOTONIC
 * on Linux 5.7 and later.
 */
#include <errno.h>
#include <fcntl.h>
#include <gpiod.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gpio.h"
#include "log.h"

struct gpio_line {
	struct gpiod_chip *chip;
	struct gpiod_line *line;
	char what[2 * GPIO_SPEC_TEXT + 8]; /* "gpiochip0 line 17", for messages */
};

static void line_free(struct gpio_line *l)
{
	if (!l)
		return;
	if (l->line)
		gpiod_line_release(l->line);
	if (l->chip)
		gpiod_chip_close(l->chip);
	free(l);
}

/* The chip and the line of s, not yet requested: NULL when either is missing (logged). */
static struct gpio_line *line_find(const struct gpio_spec *s)
{
	struct gpio_line *l = calloc(1, sizeof(*l));
	unsigned offset;

	if (!l)
		return NULL;
	l->chip = gpiod_chip_open_lookup(s->chip);
	if (!l->chip) {
		log_error("gpio: no chip '%s' (%s)", s->chip, strerror(errno));
		free(l);
		return NULL;
	}
	snprintf(l->what, sizeof(l->what), "%s line %s", gpiod_chip_name(l->chip), s->line);
	if (gpio_spec_offset(s, &offset))
		l->line = gpiod_chip_get_line(l->chip, offset);
	else
		l->line = gpiod_chip_find_line(l->chip, s->line);
	if (!l->line) {
		log_error("gpio: %s: no such line (the chip has lines 0 .. %u)", l->what,
			  gpiod_chip_num_lines(l->chip) - 1);
		gpiod_chip_close(l->chip);
		free(l);
		return NULL;
	}
	return l;
}

/* Log why requesting l failed (err an errno) and free it. */
static void request_failed(struct gpio_line *l, int err)
{
	const char *holder = NULL;

	if (err == EBUSY && gpiod_line_update(l->line) == 0)
		holder = gpiod_line_consumer(l->line);
	if (err == EBUSY)
		log_error("gpio: %s: busy (held by '%s')", l->what, holder ? holder : "unknown");
	else
		log_error("gpio: %s: %s", l->what, strerror(err));
	l->line = NULL; /* not requested: nothing to release */
	line_free(l);
}

static int flags_of(const struct gpio_spec *s)
{
	return s->active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
}

static struct gpio_line *open_output(const struct gpio_spec *s, bool value, const char *consumer)
{
	struct gpio_line *l = line_find(s);

	if (l && gpiod_line_request_output_flags(l->line, consumer, flags_of(s), value) < 0) {
		request_failed(l, errno);
		return NULL;
	}
	return l;
}

static int set(struct gpio_line *l, bool value)
{
	if (gpiod_line_set_value(l->line, value) < 0) {
		int err = errno;

		log_error("gpio: %s: setting it to %d: %s", l->what, value, strerror(err));
		return -err;
	}
	return 0;
}

static struct gpio_line *open_input(const struct gpio_spec *s, const char *consumer)
{
	struct gpio_line *l = line_find(s);
	int fd, fl;

	if (!l)
		return NULL;
	if (gpiod_line_request_both_edges_events_flags(l->line, consumer, flags_of(s)) < 0) {
		request_failed(l, errno);
		return NULL;
	}
	fd = gpiod_line_event_get_fd(l->line);
	fl = fd >= 0 ? fcntl(fd, F_GETFL) : -1;
	if (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) < 0) {
		log_error("gpio: %s: its event descriptor: %s", l->what, strerror(errno));
		line_free(l);
		return NULL;
	}
	return l;
}

static int get(struct gpio_line *l)
{
	int v = gpiod_line_get_value(l->line);

	return v < 0 ? -errno : v;
}

static int line_fd(const struct gpio_line *l)
{
	return gpiod_line_event_get_fd(l->line);
}

static int read_event(struct gpio_line *l, bool *active, uint64_t *time_ns)
{
	struct gpiod_line_event ev;

	if (gpiod_line_event_read_fd(gpiod_line_event_get_fd(l->line), &ev) < 0)
		return errno == EAGAIN ? 0 : -errno;
	*active = ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE;
	*time_ns = (uint64_t)ev.ts.tv_sec * 1000000000u + (uint64_t)ev.ts.tv_nsec;
	return 1;
}

const struct gpio_ops gpio_libgpiod = {
	.open_output = open_output,
	.set = set,
	.open_input = open_input,
	.get = get,
	.fd = line_fd,
	.read_event = read_event,
	.close = line_free,
};
