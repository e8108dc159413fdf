/* SPDX-License-Identifier: MIT */
/*
 * PNG chunks in memory, for the PNG reader's test and fuzz target: read and
 * write the big-endian u32s of a chunk, and set every chunk's CRC right
 * after its bytes were changed, so that libpng reads what was changed
 * instead of refusing it at the CRC (zlib's crc32, as libpng's own).
 */
#ifndef TESTS_PNG_CRC_H
#define TESTS_PNG_CRC_H

#include <stddef.h>
#include <stdint.h>
#include <zlib.h>

static inline uint32_t chunk_be32(const uint8_t *b)
{
	return (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3];
}

static inline void chunk_put_be32(uint8_t *b, uint32_t v)
{
	b[0] = (uint8_t)(v >> 24);
	b[1] = (uint8_t)(v >> 16);
	b[2] = (uint8_t)(v >> 8);
	b[3] = (uint8_t)v;
}

/* The CRC of a chunk of n data bytes at c (its length field): over its type and data. */
static inline uint32_t chunk_crc(const uint8_t *c, uint32_t n)
{
	return (uint32_t)crc32(crc32(0, NULL, 0), c + 4, n + 4);
}

/* Set the CRC of every whole chunk after the 8-byte signature of the len bytes at p. */
static inline void chunks_fix_crc(uint8_t *p, size_t len)
{
	size_t pos = 8;

	while (len >= 12 && pos <= len - 12) {
		uint32_t n = chunk_be32(p + pos);

		if (n > len - pos - 12)
			break;
		chunk_put_be32(p + pos + 8 + n, chunk_crc(p + pos, n));
		pos += 12 + (size_t)n;
	}
}

#endif
