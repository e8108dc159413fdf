/* SPDX-License-Identifier: MIT */
/*
 * A client's textures: premultiplied ARGB32 texels the rasterizer samples
 * (struct raster_texture), named by the client's ids, in a table per
 * client.
 *
 * An inline texture (TEXTURE, then TEXTURE_DATA) owns its texels,
 * converted from the client's format as they arrive: straight ARGB
 * premultiplied (each channel c a / 255, correctly rounded), premultiplied
 * ARGB kept with every channel clamped to its alpha, RGB565 opaque with
 * its bits replicated (r5 << 3 | r5 >> 2 ...), A8 white at that alpha.
 *
 * A memfd texture (TEXTURE_MEMFD) maps the client's memfd read-only and
 * shared. The memfd must be one (a regular file on tmpfs whose seals
 * F_GET_SEALS reads) and carry F_SEAL_SHRINK, and hold every row when it
 * is checked: it can then never be shorter, so no page of the mapping goes
 * away under a draw (no SIGBUS). Premultiplied ARGB rows at an offset and
 * stride that are multiples of 4 are sampled in place (zero copy); the
 * client keeps them premultiplied (a channel over its alpha draws wrong
 * colours in its own layer, nowhere else). Other formats and alignments
 * are converted into owned texels at creation and again, for the
 * rectangle named, at each TEXTURE_DAMAGE. Texels sampled in place are
 * scanned once when the texture is made (their pages faulted in then,
 * not by the first draw). With F_SEAL_WRITE the texels never change: a
 * converted one is unmapped once converted, and one in place is opaque
 * when the scan found it so; without it the client may write the memfd
 * and names what it changed with TEXTURE_DAMAGE.
 *
 * opaque (every alpha 255, so draws may copy) is known exactly for owned
 * texels, which count those under 255; in place, only for sealed ones.
 *
 * Mip levels (raster_mipmap_bytes) are allocated at the first trilinear
 * draw of a texture and built then; texels changed later mark their
 * rectangle, whose levels are rebuilt before the next draw that needs
 * them.
 *
 * Reading a memfd's texels (converting them, or scanning those sampled in
 * place, which faults their pages in) and building mip levels is work that
 * may take far longer than a loop turn: it is left pending when a texture
 * is made, damaged or needs its levels, and carried out by texture_work()
 * a part of rows at a time, each part costed by band.h's
 * BAND_COST_TEXEL_* and BAND_COST_PAGE. Until texture_busy() is false the
 * texture must not be sampled (its client's later requests wait).
 *
 * Memory: texture_bytes() is every byte a texture holds, owned texels,
 * mip levels and the length of a mapping (its pages are the client's, but
 * the daemon's reads fault them in: a hole punched in an unsealed memfd
 * is filled with new pages in the daemon's name). Owned by the table,
 * which its client owns.
 */
#ifndef TEXTURES_H
#define TEXTURES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "proto.h"
#include "raster.h"

/* Textures one client may hold. */
#define TEXTURE_MAX 1024u

struct texture {
	uint32_t id;
	uint32_t format;	  /* enum proto_texel_format of the client's texels */
	struct raster_texture tex; /* what draws sample */
	uint32_t *texels;	  /* owned texels; NULL when sampled in place */
	uint64_t translucent;	  /* owned texels with alpha < 255 */
	bool memfd;		  /* made by TEXTURE_MEMFD */
	bool sealed;		  /* F_SEAL_WRITE: the client's texels never change */
	uint8_t *map;		  /* the memfd's mapping, NULL when none (any more) */
	size_t map_len;
	const uint8_t *rows; /* the client's row 0 in map */
	uint32_t stride;     /* bytes from one of its rows to the next */
	uint32_t *mipmaps;   /* levels 1 ..; NULL until a trilinear draw needs them */
	struct raster_rect mip_dirty; /* texels changed since the levels were built */
	struct raster_rect unread;    /* the client's texels still to read (texture_work) */
};

/* A client's textures, sorted by id. */
struct textures {
	struct texture **v;
	uint32_t count, cap;
};

/*
 * Convert n texels of format (enum proto_texel_format) at src, packed, to
 * premultiplied ARGB32 at dst: how many of them have alpha < 255.
 */
uint32_t texture_convert(uint32_t *dst, const uint8_t *src, uint32_t n, uint32_t format);

/* What converting n texels of format costs, in band.h's units. */
uint64_t texture_convert_cost(uint32_t format, uint64_t n);

/* Bytes of the owned texels of a w x h texture. */
uint64_t texture_texel_bytes(uint32_t w, uint32_t h);

/* A w x h inline texture of format, every texel transparent black; NULL when out of memory. */
struct texture *texture_create(uint32_t id, uint32_t w, uint32_t h, uint32_t format);

/*
 * Whether fd may back the texture m describes: 0, or -EINVAL with *why
 * (not a memfd, not sealed against shrinking, too small for its rows) or
 * another negative errno. *sealed: it carries F_SEAL_WRITE.
 */
int texture_memfd_check(int fd, const struct proto_texture_memfd *m, bool *sealed,
			const char **why);

/* Bytes a memfd texture of m holds while it is made: its mapping, and its owned texels. */
uint64_t texture_memfd_bytes(const struct proto_texture_memfd *m);

/*
 * The texture of m over fd (checked by texture_memfd_check; the caller
 * still closes fd), its texels still to read (texture_busy): NULL and
 * errno when it cannot be mapped or its copy allocated.
 */
struct texture *texture_create_memfd(int fd, const struct proto_texture_memfd *m, bool sealed);

/* Write texels (r->w x r->h, packed, in the texture's format) at r, inside an inline texture. */
void texture_write(struct texture *t, const struct proto_texture_rect *r, const uint8_t *texels);

/*
 * The client changed the texels of r, inside a memfd texture: later draws
 * see them, once a converted one has read them again (texture_busy).
 */
void texture_damage(struct texture *t, const struct proto_texture_rect *r);

/* Bytes the texture holds now. */
uint64_t texture_bytes(const struct texture *t);

/* Bytes texture_mipmaps() would allocate now (0 when the levels exist). */
uint64_t texture_mipmap_need(const struct texture *t);

/*
 * Allocate the mip levels if they are not yet, all of them to be built
 * (texture_busy with levels): 0 or -ENOMEM.
 */
int texture_mipmaps(struct texture *t);

/*
 * Whether work is left before t may be sampled: the client's texels to
 * read, and with levels, mip levels to build.
 */
bool texture_busy(const struct texture *t, bool levels);

/*
 * Carry out some of that work, in order: rows of it, as many as cost at
 * most budget (band.h's units) by the model, one at least. What they cost.
 */
uint64_t texture_work(struct texture *t, bool levels, uint64_t budget);

/* Free the mip levels (they come back at the next trilinear draw). */
void texture_free_mipmaps(struct texture *t);

void texture_destroy(struct texture *t); /* NULL-safe */

/* The texture named id, or NULL. */
struct texture *textures_find(const struct textures *ts, uint32_t id);

/* Add t, destroying the texture of the same id it replaces: 0, or -ENOMEM (t not taken). */
int textures_put(struct textures *ts, struct texture *t);

/* Destroy texture id: false when there is none. */
bool textures_free(struct textures *ts, uint32_t id);

/* Bytes of all the textures. */
uint64_t textures_bytes(const struct textures *ts);

/* Destroy them all (the client is gone). */
void textures_finish(struct textures *ts);

#endif
