/* SPDX-License-Identifier: MIT */
/*
 * What a GUD display is sent for one present: the flush plan. Pure (no USB):
 * from the damage rectangles and the XRGB8888 frame, the rectangles to send,
 * each cut into bands that fit the device's buffer, every band's pixels
 * converted to the device's format and, when the device takes LZ4 and it
 * comes out smaller, compressed as one LZ4 raw block. A band is one
 * SET_BUFFER control transfer (its struct gud_set_buffer) followed by one
 * bulk OUT of its bytes.
 *
 * The cost model, in bytes. A rectangle costs its pixel bytes plus
 * GUD_FLUSH_RECT_COST: the SET_BUFFER control transfer carries 8 + 25 bytes
 * (and, with STATUS_ON_SET, a GET_STATUS of 8 + 1), but the band's transfers
 * go one after the other, each waiting for the last one's completion to
 * come back through the host controller to user space, some 100 us each:
 * about 200 us a band, what 8 KiB of high-speed bulk data (40 MB/s) take. Rectangles are merged, the pair whose bounding box
 * saves the most first, while a merge costs no more than sending both;
 * rectangles the merged one covers are dropped. When the result costs more
 * than the one bounding rectangle of all the damage (what the Linux host
 * driver always sends), that rectangle is sent instead. So a plan never
 * costs more than the bounding rectangle's pixels plus one
 * GUD_FLUSH_RECT_COST. With LZ4 the merges are judged on uncompressed
 * bytes, which a flat background compresses to almost nothing; so when
 * the rectangles are more than one, the bounding rectangle's plan is built
 * too and the one costing less in compressed bytes plus GUD_FLUSH_RECT_COST
 * a band is kept (the bands' LZ4 work done twice).
 *
 * Formats (enum gud_format, byte orders as DRM's little-endian fourccs):
 * XRGB8888, ARGB8888 (alpha 0xff), RGB565 (channels rounded to nearest, not
 * dithered), RGB888 come from convert.c. R8 is BT.601 luma,
 * Y = (77 R + 150 G + 29 B + 128) / 256 (the weights 0.299, 0.587, 0.114 in
 * 1/256). R1 is that luma thresholded (Y >= 128 lights the pixel), the
 * leftmost pixel in the most significant bit. RGB332 rounds each channel to
 * nearest (R and G to 0..7, B to 0..3); XRGB1111 keeps each channel's top
 * bit, two pixels a byte, the leftmost in the high nibble. Rows of the
 * sub-byte formats start on a byte: a rectangle's x is rounded down to a
 * multiple of 8 (R1) or 2 (XRGB1111), as the Linux host does, and its last
 * byte is padded with zero bits.
 */
#ifndef GUD_FLUSH_H
#define GUD_FLUSH_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "damage.h"
#include "gud_wire.h"

#define GUD_FLUSH_RECT_COST 8192u
/* A device's max_buffer_size of 0 (no limit), and any larger one, counts as this (64 MiB). */
#define GUD_FLUSH_MAX_BUFFER (64u << 20)

enum gud_flush_mode {
	GUD_FLUSH_RECTS,    /* the cost model's rectangles */
	GUD_FLUSH_BOUNDING, /* one bounding rectangle, as the Linux host driver sends */
};

struct gud_flush_params {
	uint8_t format;		  /* enum gud_format */
	uint32_t width, height;	  /* the mode: damage lies inside it */
	uint32_t max_buffer_size; /* the device's, 0: no limit */
	bool lz4;		  /* the device takes LZ4 and it is wanted */
	enum gud_flush_mode mode;
};

struct gud_flush_band {
	struct gud_set_buffer req; /* what SET_BUFFER sends */
	size_t offset;		   /* of its bulk bytes in the plan's data */
	size_t size;		   /* bulk bytes: compressed_length or length */
};

/* A plan's memory is kept from one build to the next; finish frees it. */
struct gud_flush_plan {
	struct gud_flush_band *band;
	size_t nbands, band_cap;
	uint8_t *data; /* the bands' bulk bytes, one after another */
	size_t data_cap;
	uint8_t *scratch; /* one band uncompressed, for LZ4 */
	size_t scratch_cap;
	size_t nrects;	      /* rectangles chosen, before banding */
	uint64_t pixel_bytes; /* uncompressed bytes of all bands */
	uint64_t bulk_bytes;  /* bytes over bulk (after LZ4) */
	struct gud_flush_plan *spare; /* with LZ4, the other plan built to compare */
};

/* The formats' bits, pitches, blocks and names are gud_wire.h's. */

/*
 * Convert rectangle r of frame (XRGB8888, stride in pixels, its X byte
 * ignored) into dst as format, tightly packed (pitch gud_format_pitch of
 * r's width), the top-left pixel of r first. r.x0 must be a multiple of
 * gud_format_block().
 */
void gud_convert_rect(uint8_t format, uint8_t *dst, const uint32_t *frame, int32_t stride,
		      struct raster_rect r);

/*
 * The rectangles to send for damage (inside width x height) under mode,
 * x rounded down to the format's block; returns how many (at most
 * DAMAGE_MAX_RECTS), written to out.
 */
size_t gud_flush_rects(const struct gud_flush_params *p, const struct damage *damage,
		       struct raster_rect out[DAMAGE_MAX_RECTS]);

/*
 * Build the plan for damage of frame. 0, -EINVAL for parameters no device
 * could take (an unknown format, damage outside the mode, a buffer smaller
 * than one block of pixels) or -ENOMEM (the plan is then empty).
 */
int gud_flush_plan_build(struct gud_flush_plan *plan, const struct gud_flush_params *p,
			 const uint32_t *frame, int32_t stride, const struct damage *damage);
void gud_flush_plan_finish(struct gud_flush_plan *plan);

#endif
