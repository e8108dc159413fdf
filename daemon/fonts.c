// SPDX-License-Identifier: MIT
/* A client's fonts: opened from a file or a sealed memfd, the table by id (fonts.h). */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fonts.h"
#include "memfd.h"
#include "text.h"

/* A refusal: err, with code and the reason formatted into text. */
static int refuse(int err, uint32_t *code, uint32_t c, char *text, size_t size, const char *fmt,
		  const char *arg)
{
	*code = c;
	snprintf(text, size, fmt, arg);
	return err;
}

/* The engine's font over bytes (release(arg) frees them once it is done): 0, or refused. */
static int open_bytes(struct text_engine *e, const uint8_t *bytes, size_t len, uint32_t index,
		      void (*release)(void *arg), void *arg, struct font_opened *out,
		      uint32_t *code, char *text, size_t size)
{
	const char *why = NULL;
	int err = 0;

	out->font = text_font_open(e, bytes, len, index, release, arg, &err, &why);
	if (out->font) {
		out->data = len;
		return 0;
	}
	if (release)
		release(arg);
	if (err == -ENOMEM)
		return refuse(err, code, PROTO_ERR_NO_MEMORY, text, size, "%s",
			      "no memory for the font");
	return refuse(err < 0 ? err : -EINVAL, code, PROTO_ERR_BAD_VALUE, text, size,
		      "not a font with outlines: %s", why ? why : "FreeType cannot read it");
}

/* All of the file's size bytes, or -errno (a file that shrank meanwhile is -EIO). */
static int read_all(int fd, uint8_t *buf, size_t size)
{
	size_t done = 0;

	while (done < size) {
		ssize_t n = read(fd, buf + done, size - done);

		if (n < 0 && errno == EINTR)
			continue;
		if (n < 0)
			return -errno;
		if (n == 0)
			return -EIO;
		done += (size_t)n;
	}
	return 0;
}

int fonts_open_file(struct text_engine *e, const char *path, uint32_t index, uint64_t left,
		    struct font_opened *out, uint32_t *code, char *text, size_t size)
{
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
	struct stat st;
	uint8_t *bytes;
	int err;

	if (fd < 0)
		return refuse(-errno, code, PROTO_ERR_BAD_VALUE, text, size, "cannot open: %s",
			      strerror(errno));
	if (fstat(fd, &st) < 0 || !S_ISREG(st.st_mode) || st.st_size == 0) {
		close(fd);
		return refuse(-EINVAL, code, PROTO_ERR_BAD_VALUE, text, size, "%s",
			      "not a regular file with bytes in it");
	}
	if ((uint64_t)st.st_size > PROTO_MAX_FONT_BYTES || (uint64_t)st.st_size > left) {
		close(fd);
		return refuse(-E2BIG, code, PROTO_ERR_LIMIT, text, size, "%s",
			      (uint64_t)st.st_size > PROTO_MAX_FONT_BYTES
				      ? "font file over 64 MiB"
				      : "font over the per-client memory limit");
	}
	bytes = malloc((size_t)st.st_size);
	err = bytes ? read_all(fd, bytes, (size_t)st.st_size) : -ENOMEM;
	close(fd);
	if (err < 0) {
		free(bytes);
		return err == -ENOMEM ? refuse(err, code, PROTO_ERR_NO_MEMORY, text, size, "%s",
					       "no memory for the font")
				      : refuse(err, code, PROTO_ERR_BAD_VALUE, text, size,
					       "cannot read: %s", strerror(-err));
	}
	return open_bytes(e, bytes, (size_t)st.st_size, index, free, bytes, out, code, text, size);
}

/* A memfd font's mapping, unmapped when the engine lets go of the font. */
struct mapping {
	void *addr;
	size_t len;
};

static void unmap(void *arg)
{
	struct mapping *m = arg;

	munmap(m->addr, m->len);
	free(m);
}

int fonts_open_memfd(struct text_engine *e, int fd, const struct proto_font_memfd *m,
		     uint64_t left, struct font_opened *out, uint32_t *code, char *text,
		     size_t size)
{
	uint64_t start = m->offset & ~((uint64_t)sysconf(_SC_PAGESIZE) - 1);
	const char *why = "";
	struct mapping *map;
	int seals, err = memfd_check(fd, m->offset + m->length, &seals, &why);

	if (err == -ERANGE)
		why = "the memfd is smaller than its font";
	else if (!err && !(seals & F_SEAL_WRITE))
		why = "the memfd is not sealed against writing (F_SEAL_WRITE)";
	if (err || !(seals & F_SEAL_WRITE))
		return refuse(-EINVAL, code, PROTO_ERR_BAD_VALUE, text, size, "%s", why);
	if (m->offset + m->length - start > left)
		return refuse(-E2BIG, code, PROTO_ERR_LIMIT, text, size, "%s",
			      "font over the per-client memory limit");
	map = malloc(sizeof(*map));
	if (!map)
		return refuse(-ENOMEM, code, PROTO_ERR_NO_MEMORY, text, size, "%s",
			      "no memory for the font");
	map->len = (size_t)(m->offset + m->length - start);
	map->addr = mmap(NULL, map->len, PROT_READ, MAP_SHARED, fd, (off_t)start);
	if (map->addr == MAP_FAILED) {
		free(map);
		return refuse(-EINVAL, code, PROTO_ERR_BAD_VALUE, text, size, "%s",
			      "the memfd cannot be mapped for reading");
	}
	err = open_bytes(e, (const uint8_t *)map->addr + (m->offset - start), (size_t)m->length,
			 m->index, unmap, map, out, code, text, size);
	if (!err)
		out->data = map->len;
	return err;
}

uint64_t fonts_opened_bytes(struct font_opened f)
{
	return f.data + text_font_bytes(f.font);
}

static struct font_slot *slot(const struct fonts *fs, uint32_t id)
{
	for (uint32_t i = 0; i < PROTO_MAX_FONTS; i++)
		if (fs->v[i].id == id)
			return (struct font_slot *)&fs->v[i];
	return NULL;
}

struct text_font *fonts_find(const struct fonts *fs, uint32_t id)
{
	struct font_slot *s = id ? slot(fs, id) : NULL;

	return s ? s->font : NULL;
}

uint64_t fonts_bytes_of(const struct fonts *fs, uint32_t id)
{
	struct font_slot *s = id ? slot(fs, id) : NULL;

	return s ? s->data + text_font_bytes(s->font) : 0;
}

int fonts_put(struct fonts *fs, uint32_t id, struct font_opened f)
{
	struct font_slot *s = slot(fs, id);

	if (s) {
		text_font_destroy(s->font);
	} else {
		s = slot(fs, 0);
		if (!s) {
			text_font_destroy(f.font);
			return -E2BIG;
		}
		fs->count++;
	}
	*s = (struct font_slot){id, f.font, f.data};
	return 0;
}

bool fonts_close(struct fonts *fs, uint32_t id)
{
	struct font_slot *s = id ? slot(fs, id) : NULL;

	if (!s)
		return false;
	text_font_destroy(s->font);
	*s = (struct font_slot){0, NULL, 0};
	fs->count--;
	return true;
}

uint64_t fonts_bytes(const struct fonts *fs)
{
	uint64_t n = 0;

	/* asked before every draw: the slots are looked at only while open fonts remain */
	for (uint32_t i = 0, seen = 0; seen < fs->count && i < PROTO_MAX_FONTS; i++) {
		if (fs->v[i].id) {
			n += fs->v[i].data + text_font_bytes(fs->v[i].font);
			seen++;
		}
	}
	return n;
}

void fonts_finish(struct fonts *fs)
{
	for (uint32_t i = 0; i < PROTO_MAX_FONTS; i++)
		if (fs->v[i].id)
			fonts_close(fs, fs->v[i].id);
}
