/* SPDX-License-Identifier: MIT */
/*
 * rasterctl's textures: an image read from a PNG (pngin.h) made a texture
 * of the daemon, through a sealed memfd when it is large, else inline.
 */
#ifndef UPLOAD_H
#define UPLOAD_H

#include <stdint.h>

#include "pngin.h"
#include "rasterd.h"

/* Images of more bytes than this travel in a memfd, the others through the socket. */
#define UPLOAD_MEMFD_BYTES (256u * 1024)

/*
 * Make texture id of conn from img (straight ARGB8888). Over
 * UPLOAD_MEMFD_BYTES, the texels are written to a memfd sealed against
 * shrinking, growing and writing, which the daemon maps; else they are
 * sent in TEXTURE_DATA requests. 0, or a negative errno: the library's, or
 * that of making the memfd.
 */
int upload_texture(struct rd_conn *conn, uint32_t id, const struct pngin_image *img);

#endif
