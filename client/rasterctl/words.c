// SPDX-License-Identifier: MIT
/* The scene format's enumerated words (words.h). */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "words.h"

#define NAMES(...) (const char *const[]){__VA_ARGS__}, \
	sizeof((const char *const[]){__VA_ARGS__}) / sizeof(const char *)

static const struct words lists[WORDS_COUNT] = {
	[WORDS_AA] = {"aa", "antialiasing mode", NAMES("none", "exact", "grid2", "grid4",
		      "grid8", "grid16", "jitter", "stochastic", "adaptive")},
	[WORDS_CAP] = {"cap", "cap", NAMES("butt", "round", "square")},
	[WORDS_JOIN] = {"join", "join", NAMES("miter", "round", "bevel")},
	[WORDS_FILL_RULE] = {"fill-rule", "fill rule", NAMES("nonzero", "even-odd")},
	[WORDS_TOPOLOGY] = {"topology", "topology", NAMES("list", "strip", "fan")},
	[WORDS_FUNC] = {"func", "function", NAMES("never", "less", "lequal", "equal",
			"greater", "gequal", "notequal", "always")},
	[WORDS_ON_OFF] = {"on-off", "switch", NAMES("on", "off")},
	[WORDS_DEPTH_WRITE] = {"depth-write", "depth write", NAMES("write", "nowrite")},
	[WORDS_VISIBILITY] = {"visibility", "visibility", NAMES("visible", "hidden")},
	[WORDS_BUFFER] = {"buffer", "buffer", NAMES("depth", "stencil", "mask", "accum",
			  "all")},
	[WORDS_STENCIL_OP] = {"stencil-op", "stencil op", NAMES("keep", "zero", "replace",
			      "incr", "decr", "incr-wrap", "decr-wrap", "invert")},
	[WORDS_MASK_OP] = {"mask-op", "mask op", NAMES("replace", "intersect", "union",
			   "subtract")},
	[WORDS_ACCUM] = {"accum", "accum op", NAMES("load", "accum", "mult", "add", "return")},
	[WORDS_TIME] = {"time", "time sampling", NAMES("regular", "jitter", "stochastic")},
	[WORDS_METHOD] = {"method", "fill method", NAMES("scanline", "tessellate")},
	[WORDS_BLEND] = {"blend", "blend operator", NAMES("src-over", "src", "add",
			 "multiply", "screen", "dst-out")},
	[WORDS_FILTER] = {"filter", "filter", NAMES("nearest", "bilinear", "trilinear")},
	[WORDS_WRAP] = {"wrap", "wrap", NAMES("clamp", "repeat", "mirror")},
	[WORDS_ALIGN] = {"align", "align", NAMES("start", "center", "end", "left", "right")},
	[WORDS_BASELINE] = {"baseline", "baseline", NAMES("alphabetic", "top", "middle",
			    "bottom")},
	[WORDS_DIRECTION] = {"direction", "direction", NAMES("auto", "ltr", "rtl")},
	[WORDS_HINTING] = {"hinting", "hinting", NAMES("none", "light")},
};

const struct words *words_get(enum words_kind k)
{
	return &lists[k];
}

const struct words *words_by_kind(const char *kind)
{
	for (unsigned k = 0; k < WORDS_COUNT; k++)
		if (!strcmp(kind, lists[k].kind))
			return &lists[k];
	return NULL;
}

int words_find(enum words_kind k, const char *s)
{
	for (unsigned i = 0; i < lists[k].n; i++)
		if (!strcmp(s, lists[k].names[i]))
			return (int)i;
	return -1;
}

int words_unknown(char *why, size_t cap, enum words_kind k, const char *s, const char *also)
{
	const struct words *l = &lists[k];
	size_t len = (size_t)snprintf(why, cap, "unknown %s '%.40s' (valid:%s%s", l->what, s,
				      also ? " " : "", also ? also : "");

	for (unsigned i = 0; i < l->n && len < cap; i++)
		len += (size_t)snprintf(why + len, cap - len, " %s", l->names[i]);
	if (len < cap)
		snprintf(why + len, cap - len, ")");
	return -EINVAL;
}
