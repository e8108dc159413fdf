/* SPDX-License-Identifier: MIT */
/*
 * A client's fonts (FONT_OPEN, FONT_MEMFD): text engine fonts named by the
 * client's ids, at most PROTO_MAX_FONTS, a new one of an id in use
 * replacing the old. Their bytes count against the client's memory limit
 * (session_memory): a file's bytes read into memory, a memfd's mapping,
 * and what the engine holds for each (its face, shaper and tables).
 *
 * A file is opened without following the client anywhere it should not
 * block the daemon: O_NONBLOCK, so that a FIFO or a device answers at
 * once; it must be a regular file of at most PROTO_MAX_FONT_BYTES, and is
 * read whole into memory, so that no later change to it reaches the
 * engine. A memfd must be sealed against shrinking and writing
 * (memfd.h): it is mapped read-only and read in place for as long as the
 * font is open, since its bytes can never change.
 *
 * Owned by the client; the engine outlives every client.
 */
#ifndef FONTS_H
#define FONTS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "proto.h"

struct text_engine;
struct text_font;

struct font_slot {
	uint32_t id;		/* 0: free */
	struct text_font *font;
	uint64_t bytes;		/* its font bytes and the engine's */
};

struct fonts {
	struct font_slot v[PROTO_MAX_FONTS];
	uint32_t count;
};

/* A font and the bytes it holds, open, not yet in a table (fonts_open_*). */
struct font_opened {
	struct text_font *font;
	uint64_t bytes;
};

/*
 * Open the face index of the font file at path (absolute) within left
 * bytes: 0 and *out, or a negative errno with *code (enum proto_error)
 * and the reason in text (size bytes): -ENOENT, -EACCES ... from open,
 * -EINVAL not a regular file or not a font, -E2BIG over
 * PROTO_MAX_FONT_BYTES or left, -ENOMEM.
 */
int fonts_open_file(struct text_engine *e, const char *path, uint32_t index, uint64_t left,
		    struct font_opened *out, uint32_t *code, char *text, size_t size);

/*
 * Open the face index of bytes [offset, offset + length) of memfd fd
 * (the caller closes fd) within left bytes, as fonts_open_file.
 */
int fonts_open_memfd(struct text_engine *e, int fd, const struct proto_font_memfd *m,
		     uint64_t left, struct font_opened *out, uint32_t *code, char *text,
		     size_t size);

/* The font named id, or NULL. */
struct text_font *fonts_find(const struct fonts *fs, uint32_t id);

/* The bytes font id holds, 0 when there is none. */
uint64_t fonts_bytes_of(const struct fonts *fs, uint32_t id);

/*
 * Put f under id, destroying the font it replaces: 0, or -E2BIG when the
 * table is full (f destroyed then).
 */
int fonts_put(struct fonts *fs, uint32_t id, struct font_opened f);

/* Destroy font id: false when there is none. */
bool fonts_close(struct fonts *fs, uint32_t id);

/* Bytes of all the fonts. */
uint64_t fonts_bytes(const struct fonts *fs);

/* Destroy them all (the client is gone; no layout of theirs is left). */
void fonts_finish(struct fonts *fs);

#endif
