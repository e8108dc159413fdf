/* SPDX-License-Identifier: MIT */
/* The panel's GPIO words on the command line (gpio_spec.h). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "gpio_spec.h"

static int fail(const char **why, const char *text)
{
	*why = text;
	return -EINVAL;
}

/* Copy the field [b, e) into out (cap bytes): false when empty or too long. */
static bool field(const char *b, const char *e, char *out, size_t cap)
{
	size_t n = (size_t)(e - b);

	if (n == 0 || n >= cap)
		return false;
	memcpy(out, b, n);
	out[n] = '\0';
	return true;
}

static bool all_digits(const char *s)
{
	if (!*s)
		return false;
	for (; *s; s++) {
		if (*s < '0' || *s > '9')
			return false;
	}
	return true;
}

bool gpio_spec_offset(const struct gpio_spec *s, unsigned *offset)
{
	if (!all_digits(s->line))
		return false;
	*offset = (unsigned)strtoul(s->line, NULL, 10);
	return true;
}

/* An MS field: 1 .. GPIO_RESET_MAX_MS. */
static int parse_ms(const char *word, uint32_t *ms, const char **why)
{
	if (!all_digits(word) || strlen(word) > 4)
		return fail(why, "the reset pulse wants MS, 1 .. 1000");
	*ms = (uint32_t)strtoul(word, NULL, 10);
	if (*ms < 1 || *ms > GPIO_RESET_MAX_MS)
		return fail(why, "the reset pulse wants MS, 1 .. 1000");
	return 0;
}

/* The words after LINE: [active-low][:MS] (MS only when ms is not NULL). */
static int parse_tail(const char *p, struct gpio_spec *s, uint32_t *ms, const char **why)
{
	char word[16];

	while (*p) {
		const char *e = strchr(p, ':');

		if (!e)
			e = p + strlen(p);
		if (!field(p, e, word, sizeof(word)))
			return fail(why, ms ? "after LINE only :active-low and :MS may follow"
					    : "after LINE only :active-low may follow");
		if (strcmp(word, "active-low") == 0 && !s->active_low && (!ms || *ms == 0))
			s->active_low = true;
		else if (ms && *ms == 0 && word[0] >= '0' && word[0] <= '9') {
			if (parse_ms(word, ms, why) < 0)
				return -EINVAL;
		} else
			return fail(why, ms ? "after LINE only :active-low and then :MS may follow"
					    : "after LINE only :active-low may follow");
		p = *e ? e + 1 : e;
		if (*e && !*p)
			return fail(why, "empty word at the end");
	}
	return 0;
}

int gpio_spec_parse(const char *arg, struct gpio_spec *s, uint32_t *ms, const char **why)
{
	const char *c = strchr(arg, ':'), *l, *e;
	unsigned offset;
	int ret;

	memset(s, 0, sizeof(*s));
	if (ms)
		*ms = 0;
	if (!c || !field(arg, c, s->chip, sizeof(s->chip)))
		return fail(why, "wants CHIP:LINE (CHIP 1 .. 63 bytes)");
	l = c + 1;
	e = strchr(l, ':');
	if (!e)
		e = l + strlen(l);
	if (!field(l, e, s->line, sizeof(s->line)))
		return fail(why, "wants CHIP:LINE (LINE a number or a name of 1 .. 63 bytes)");
	if (gpio_spec_offset(s, &offset) && (strlen(s->line) > 5 || offset > 65535))
		return fail(why, "a line number is 0 .. 65535");
	ret = *e ? (e[1] ? parse_tail(e + 1, s, ms, why) : fail(why, "empty word at the end")) : 0;
	if (ret == 0 && ms && *ms == 0)
		*ms = GPIO_RESET_DEFAULT_MS;
	return ret;
}

static bool name_char(char ch)
{
	return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
	       ch == '_' || ch == '-';
}

int gpio_spec_parse_button(const char *arg, struct gpio_button_spec *b, const char **why)
{
	const char *eq = strchr(arg, '=');

	memset(b, 0, sizeof(*b));
	if (!eq || !field(arg, eq, b->name, sizeof(b->name)))
		return fail(why, "wants NAME=CHIP:LINE[:active-low] (NAME 1 .. 15 characters)");
	for (const char *p = b->name; *p; p++) {
		if (!name_char(*p))
			return fail(why, "a button's NAME is made of A-Z a-z 0-9 _ -");
	}
	return gpio_spec_parse(eq + 1, &b->line, NULL, why);
}
