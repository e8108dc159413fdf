/* SPDX-License-Identifier: MIT */
/*
 * The mem backend: a double-buffered framebuffer in a shared-memory file
 * (layout and reader protocol in mem_format.h). Headless use and tests.
 * Blanking sets the header's blanked flag; presents go on.
 *
 * Arguments (spec.h): [WxH][:FORMAT][,file=PATH][,dither]; the default is an
 * 800x480 XRGB8888 panel (a common embedded size) in /run/rasterd/rasterd.mem.
 */
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/inotify.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "backend.h"
#include "clock.h"
#include "damage.h"
#include "log.h"
#include "backends.h"
#include "mem_format.h"
#include "proto.h"
#include "spec.h"

#define MEM_ALIGN 4096u

struct backend {
	struct backend_listener listener;
	struct backend_desc desc;
	struct mem_spec spec;
	int fd;
	int watch_fd;	/* inotify on the file, or -1: then its size is checked every frame */
	bool whole;	/* the file is still as long as the map */
	void *map;
	size_t map_size;
	struct mem_header *hdr;
	struct damage_ages ages;
};

static uint32_t page_stride(const struct backend_desc *d)
{
	return (d->width * proto_format_bpp(d->format) + 3) & ~3u;
}

static int map_file(struct backend *b)
{
	int ret;
	uint32_t stride = page_stride(&b->desc);
	size_t page = ((size_t)stride * b->desc.height + MEM_ALIGN - 1) & ~(size_t)(MEM_ALIGN - 1);

	b->map_size = MEM_ALIGN + MEM_PAGES * page;
	b->fd = open(b->spec.path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
	if (b->fd < 0)
		return -errno;
	/*
	 * Truncating first zeroes stale pages: both start black. Allocating
	 * the blocks now reports a full file system here, not as SIGBUS in
	 * a frame.
	 */
	if (ftruncate(b->fd, 0) < 0)
		return -errno;
	ret = posix_fallocate(b->fd, 0, (off_t)b->map_size);
	if (ret)
		return -ret;
	b->map = mmap(NULL, b->map_size, PROT_READ | PROT_WRITE, MAP_SHARED, b->fd, 0);
	if (b->map == MAP_FAILED) {
		b->map = NULL;
		return -errno;
	}
	/*
	 * The file is all zeros: writing them faults every page in now rather
	 * than in the first frames' conversion (a frame's worth of faults).
	 */
	memset((uint8_t *)b->map + MEM_ALIGN, 0, MEM_PAGES * page);
	b->hdr = b->map;
	*b->hdr = (struct mem_header){
		.magic = MEM_MAGIC,
		.version = MEM_VERSION,
		.header_size = MEM_ALIGN,
		.page_size = (uint32_t)page,
		.width = b->desc.width,
		.height = b->desc.height,
		.stride = stride,
		.format = b->desc.format,
	};
	return 0;
}

static bool file_whole(const struct backend *b)
{
	struct stat st;

	return fstat(b->fd, &st) == 0 && (uint64_t)st.st_size >= b->map_size;
}

/* Without a watch (no inotify, or out of instances) the size is checked every frame. */
static void watch_file(struct backend *b)
{
	b->whole = true;
	b->watch_fd = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
	if (b->watch_fd >= 0 && inotify_add_watch(b->watch_fd, b->spec.path, IN_MODIFY) >= 0)
		return;
	log_warn("mem backend: cannot watch %s (%s); checking its size every frame", b->spec.path,
		 strerror(errno));
	if (b->watch_fd >= 0)
		close(b->watch_fd);
	b->watch_fd = -1;
}

static void mem_destroy(struct backend *b)
{
	if (!b)
		return;
	if (b->map)
		munmap(b->map, b->map_size);
	if (b->fd >= 0)
		close(b->fd);
	if (b->watch_fd >= 0)
		close(b->watch_fd);
	spec_finish_mem(&b->spec);
	free(b);
}

static struct backend *mem_create(const char *args, const struct backend_listener *l)
{
	struct backend *b = calloc(1, sizeof(*b));
	int ret;

	if (!b)
		return NULL;
	b->fd = b->watch_fd = -1;
	b->listener = *l;
	if (spec_parse_mem(args, &b->spec) < 0)
		goto fail;
	b->desc = (struct backend_desc){b->spec.width, b->spec.height, b->spec.format};
	ret = map_file(b);
	if (ret < 0) {
		log_error("mem backend: %s: %s", b->spec.path, strerror(-ret));
		goto fail;
	}
	watch_file(b);
	damage_ages_init(&b->ages, MEM_PAGES, b->desc.width, b->desc.height);
	log_info("mem backend: %ux%u %s in %s", b->desc.width, b->desc.height,
		 proto_format_name(b->desc.format), b->spec.path);
	return b;
fail:
	mem_destroy(b);
	return NULL;
}

static void mem_describe(const struct backend *b, struct backend_desc *out)
{
	*out = b->desc;
}

static int mem_fd(const struct backend *b)
{
	return b->watch_fd;
}

static int write_frame(struct backend *b, const uint32_t *frame, int32_t stride,
		       const struct damage *damage)
{
	struct mem_header *h = b->hdr;
	unsigned back = 1 - __atomic_load_n(&h->front, __ATOMIC_RELAXED);
	struct backend_target page = {
		(uint8_t *)b->map + h->header_size + (size_t)back * h->page_size,
		h->stride,
		h->format,
		b->spec.dither,
	};

	backend_upload(&b->ages, back, damage, frame, stride, &page);
	__atomic_store_n(&h->front, back, __ATOMIC_RELEASE);
	uint64_t number = __atomic_load_n(&h->frame, __ATOMIC_RELAXED) + 1;
	__atomic_store_n(&h->frame, number, __ATOMIC_RELEASE);
	/* The next present's pixel writes must not overtake the new frame number. */
	__atomic_thread_fence(__ATOMIC_SEQ_CST);
	b->listener.presented(b->listener.data, number, clock_now_ns());
	return 0;
}

/*
 * Someone else may shrink the file; touching the map past its end would
 * kill the daemon with SIGBUS. Frames then fail with -EIO instead. The size
 * is checked when inotify reports a change to the file (the daemon's own
 * writes through the map report none), not at every frame: a truncation
 * after the events of the loop turn that presents was read is not caught.
 */
static int mem_present(struct backend *b, const uint32_t *frame, int32_t stride,
		       const struct damage *damage)
{
	if (b->watch_fd < 0)
		b->whole = file_whole(b);
	if (!b->whole) {
		log_error("mem backend: %s was truncated; frames are not shown", b->spec.path);
		return -EIO;
	}
	return write_frame(b, frame, stride, damage);
}

/* The file changed: drain the events, look at its size again. */
static int mem_dispatch(struct backend *b)
{
	char events[4096] __attribute__((aligned(__alignof__(struct inotify_event))));
	ssize_t n;

	do
		n = read(b->watch_fd, events, sizeof(events));
	while (n > 0);
	b->whole = file_whole(b);
	return n < 0 && errno != EAGAIN ? -errno : 0;
}

/* Blanked is the header's flag: readers see it, frames go on being written. */
static int mem_blank(struct backend *b, bool blank)
{
	__atomic_store_n(&b->hdr->blanked, blank ? 1u : 0u, __ATOMIC_RELEASE);
	return 0;
}

const struct backend_impl backend_mem = {
	.name = "mem",
	.usage = "mem[:WxH][:FORMAT][,file=PATH][,dither]  shared-memory framebuffer, default "
		 "800x480:xrgb8888 in " MEM_DEFAULT_FILE "; FORMAT: xrgb8888 argb8888 "
		 "rgb565 rgb888 xbgr8888 bgr565",
	.create = mem_create,
	.destroy = mem_destroy,
	.describe = mem_describe,
	.fd = mem_fd,
	.present = mem_present,
	.dispatch = mem_dispatch,
	.blank = mem_blank,
};
