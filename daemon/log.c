/* SPDX-License-Identifier: MIT */
/* The daemon's log: one line per message on stderr, prefixed by its level. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "log.h"

/* The one process-wide setting of the log; set once from the command line. */
static enum log_level log_max_level = LOG_LEVEL_INFO;

static const char *const level_names[] = {
	[LOG_LEVEL_ERROR] = "error",
	[LOG_LEVEL_WARN] = "warn",
	[LOG_LEVEL_INFO] = "info",
	[LOG_LEVEL_DEBUG] = "debug",
};

void log_set_level(enum log_level level)
{
	log_max_level = level;
}

int log_parse_level(const char *name)
{
	for (size_t i = 0; i < sizeof(level_names) / sizeof(level_names[0]); i++) {
		if (strcmp(name, level_names[i]) == 0)
			return (int)i;
	}
	return -1;
}

void log_msg(enum log_level level, const char *fmt, ...)
{
	char line[512];
	va_list ap;

	if (level > log_max_level)
		return;
	va_start(ap, fmt);
	vsnprintf(line, sizeof(line), fmt, ap);
	va_end(ap);
	/* One fprintf per line so concurrent writers to the journal do not interleave. */
	fprintf(stderr, "rasterd: %s: %s\n", level_names[level], line);
}
