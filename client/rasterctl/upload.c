// SPDX-License-Identifier: MIT
/* Textures of rasterctl from images read (upload.h): inline, or in a sealed memfd. */
#include <errno.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include "upload.h"

static int write_all(int fd, const void *data, size_t n)
{
	const uint8_t *p = data;
	ssize_t w;

	while (n) {
		w = write(fd, p, n);
		if (w < 0 && errno == EINTR)
			continue;
		if (w <= 0)
			return w < 0 ? -errno : -EIO;
		p += w;
		n -= (size_t)w;
	}
	return 0;
}

/* The texels in a memfd of their own, sealed: they can change no more, nor its size. */
static int upload_memfd(struct rd_conn *conn, uint32_t id, const struct pngin_image *img)
{
	int fd = memfd_create("rasterctl-texture", MFD_CLOEXEC | MFD_ALLOW_SEALING);
	int ret;

	if (fd < 0)
		return -errno;
	ret = write_all(fd, img->px, (size_t)img->w * img->h * 4);
	if (ret == 0 && fcntl(fd, F_ADD_SEALS, F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE) < 0)
		ret = -errno;
	if (ret == 0)
		ret = rd_texture_memfd(conn, id, img->w, img->h, RD_TEXEL_ARGB8888, fd, 0,
				       img->w * 4);
	close(fd);
	return ret;
}

int upload_texture(struct rd_conn *conn, uint32_t id, const struct pngin_image *img)
{
	if ((uint64_t)img->w * img->h * 4 > UPLOAD_MEMFD_BYTES)
		return upload_memfd(conn, id, img);
	return rd_texture(conn, id, img->w, img->h, RD_TEXEL_ARGB8888, img->px, img->w * 4);
}
