/* SPDX-License-Identifier: MIT */
/*
 * The enumerated words of the scene format (aa modes, blend operators,
 * filters, ...): one table, which the parser matches against, its errors
 * list, and rasterctl --list-words prints for the shell's completion.
 * Each list is in its enum's order. Pure: no I/O.
 */
#ifndef WORDS_H
#define WORDS_H

#include <stddef.h>

enum words_kind {
	WORDS_AA,
	WORDS_CAP,
	WORDS_JOIN,
	WORDS_FILL_RULE,
	WORDS_TOPOLOGY,
	WORDS_FUNC,		/* depth and stencil functions */
	WORDS_ON_OFF,
	WORDS_DEPTH_WRITE,
	WORDS_VISIBILITY,
	WORDS_BUFFER,		/* RD_BUFFER_* bit order, then all */
	WORDS_STENCIL_OP,
	WORDS_MASK_OP,
	WORDS_ACCUM,
	WORDS_TIME,
	WORDS_METHOD,
	WORDS_BLEND,
	WORDS_FILTER,
	WORDS_WRAP,
	WORDS_ALIGN,
	WORDS_BASELINE,
	WORDS_DIRECTION,
	WORDS_HINTING,
	WORDS_COUNT
};

struct words {
	const char *kind;	/* the list's name for --list-words ("aa", "blend") */
	const char *what;	/* what a word of it is, for errors ("antialiasing mode") */
	const char *const *names;
	unsigned n;
};

/* List k (< WORDS_COUNT). */
const struct words *words_get(enum words_kind k);

/* The list named kind, or NULL. */
const struct words *words_by_kind(const char *kind);

/* The index of s in list k, or -1. */
int words_find(enum words_kind k, const char *s);

/*
 * Write "unknown WHAT 'S' (valid: [ALSO ]A B C ...)" into why, of cap
 * bytes (also: more valid words before the list's, or NULL): -EINVAL.
 */
int words_unknown(char *why, size_t cap, enum words_kind k, const char *s, const char *also);

#endif
