/* SPDX-License-Identifier: MIT */
/*
 * Textures, images and blend operators through the real daemon, with raw
 * protocol messages and descriptors passed by sendmsg() here. An inline
 * texture uploaded in chunks and drawn 1:1 shows its texels on the front
 * page, premultiplied in double over the black layer; a rectangle written
 * later replaces just those; a memfd texture shows what the same texels
 * inline do, in place or converted; memfds without F_SEAL_SHRINK, too
 * small for their rows, and descriptors that are not memfds (a pipe, a
 * socket, a plain file, /dev/zero) are refused; a sealed memfd cannot be
 * shrunk by its client and the daemon goes on drawing from it; a
 * descriptor that came with another message is not taken, and spam of
 * them leaves the daemon's descriptor count as it was; textures over the
 * memory limit or the count limit are refused, replacing one frees it, and
 * they go with their client (the memfd's mapping gone from the daemon's
 * maps, the memory back); a textured mesh samples its texture, a mesh
 * naming a texture that does not exist is refused; SET_BLEND's operators
 * on known pixels equal their formulas in double within 1/255; an image
 * drawn band by band equals it drawn at once by the rasterizer here; and a
 * memfd texture too large to convert in one loop turn, whose mip levels
 * too are built in parts, shows every texel 1:1 (its first and last rows
 * and columns) and, minified trilinear, what the rasterizer draws here
 * from the levels built at once.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <unistd.h>

#include "band.h"
#include "check.h"
#include "harness.h"
#include "textures.h"

/* The daemon is built like this test: with ASan, its allocator keeps what is freed. */
#if defined(__SANITIZE_ADDRESS__)
#define TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TEST_ASAN 1
#endif
#endif
#ifndef TEST_ASAN
#define TEST_ASAN 0
#endif

#define W 64
#define H 48
#define TW 40
#define TH 30
#define TX 5 /* where the 1:1 image goes */
#define TY 7

static struct daemon d;

/* Whether the requests since the last check were all carried out without an ERROR. */
static bool all_ok(struct client *c, const char *what)
{
	struct answer a = client_answer(c);

	CHECK(a.synced && a.errors == 0, "%s: %d errors, the first %u \"%s\"", what, a.errors,
	      a.code, a.text);
	return a.synced && a.errors == 0;
}

/* Whether the requests since the last check got one ERROR, of code, whose text starts with text. */
static void refused(struct client *c, uint32_t code, const char *text, const char *what)
{
	struct answer a = client_answer(c);

	CHECK(a.synced && a.errors == 1 && a.code == code && !strncmp(a.text, text, strlen(text)),
	      "%s: %d errors, the first %u \"%s\"; wanted %u \"%s\"", what, a.errors, a.code, a.text,
	      code, text);
}

static void texture(struct client *c, uint32_t id, uint32_t w, uint32_t h, uint32_t format)
{
	struct proto_texture t = {id, w, h, format};

	client_send(c, PROTO_TEXTURE, 0, &t, sizeof(t), NULL, 0);
}

/*
 * TEXTURE_DATA of the rectangle x, y, w, h from src, its first texel, in
 * rows of src_w texels.
 */
static void texture_data(struct client *c, uint32_t id, uint32_t format, uint32_t x, uint32_t y,
			 uint32_t w, uint32_t h, const void *src, uint32_t src_w)
{
	static uint8_t rows[PROTO_MAX_MESSAGE];
	unsigned bpp = proto_texel_bpp(format);
	struct proto_texture_rect r = {id, format, x, y, w, h};

	for (uint32_t j = 0; j < h; j++)
		memcpy(rows + (size_t)j * w * bpp, (const uint8_t *)src + (size_t)j * src_w * bpp,
		       (size_t)w * bpp);
	client_send(c, PROTO_TEXTURE_DATA, 0, &r, sizeof(r), rows, (size_t)w * h * bpp);
}

/* The rectangle x, y, w, h of the TW x TH texels to texture id. */
static void upload(struct client *c, uint32_t id, uint32_t x, uint32_t y, uint32_t w, uint32_t h,
		   const uint32_t *t)
{
	texture_data(c, id, PROTO_TEXEL_ARGB8888, x, y, w, h, t + y * TW + x, TW);
}

/* IMAGE of texture id into the quad q (float32 corners). */
static void image(struct client *c, uint32_t id, uint32_t filter, const float q[8])
{
	struct proto_image i = {id, filter};

	client_send(c, PROTO_IMAGE, 0, &i, sizeof(i), q, 8 * sizeof(float));
}

/* The image of a TW x TH texture at TX, TY, 1:1. */
static void image_1to1(struct client *c, uint32_t id)
{
	const float q[8] = {TX, TY, TX + TW, TY, TX + TW, TY + TH, TX, TY + TH};

	image(c, id, PROTO_FILTER_NEAREST, q);
}

static uint32_t texture_memfd(struct client *c, const struct proto_texture_memfd *m, int fd)
{
	return client_send_fds(c, PROTO_TEXTURE_MEMFD, m, sizeof(*m), &fd, fd >= 0 ? 1 : 0);
}

/* A memfd named name of size bytes holding data at offset, then sealed with seals. */
static int memfd(const char *name, size_t size, const void *data, size_t len, size_t offset,
		 unsigned seals)
{
	int fd = memfd_create(name, MFD_CLOEXEC | MFD_ALLOW_SEALING);

	if (fd < 0 || ftruncate(fd, (off_t)size) < 0 ||
	    (len && pwrite(fd, data, len, (off_t)offset) != (ssize_t)len) ||
	    (seals && fcntl(fd, F_ADD_SEALS, seals) < 0)) {
		CHECK(0, "memfd %s: %s", name, strerror(errno));
		if (fd >= 0)
			close(fd);
		return -1;
	}
	return fd;
}

/* Random straight ARGB texels, a few of them opaque and transparent. */
static void random_texels(uint32_t *t, size_t n, unsigned seed)
{
	srand(seed);
	for (size_t i = 0; i < n; i++) {
		uint32_t a = (uint32_t)rand() % 300;

		a = a >= 256 ? (a < 280 ? 255 : 0) : a;
		t[i] = a << 24 | ((uint32_t)rand() & 0xffffff);
	}
}

/* A straight texel premultiplied in double, rounded: what it shows over black. */
static uint32_t premul_ref(uint32_t p)
{
	double a = (p >> 24) / 255.0;
	uint32_t out = 0;

	for (int s = 0; s < 24; s += 8)
		out |= (uint32_t)floor((p >> s & 255) * a + 0.5) << s;
	return out;
}

/* Present and read the front page (freed by the caller): 0 or -1. */
static int shown(struct client *c, struct front *f)
{
	if (!client_present_wait(c) || front_read(&d, f) < 0) {
		CHECK(0, "present and read the front page");
		return -1;
	}
	return 0;
}

/*
 * Pixels of the front page that differ from want inside the 1:1 image
 * (want TW x TH, 0x00RRGGBB) or from black outside it.
 */
static int image_diffs(const struct front *f, const uint32_t *want)
{
	int bad = 0;

	for (int y = 0; y < H; y++) {
		for (int x = 0; x < W; x++) {
			bool in = x >= TX && x < TX + TW && y >= TY && y < TY + TH;
			uint32_t w = in ? want[(y - TY) * TW + x - TX] : 0;

			bad += f->xrgb[y * W + x] != w;
		}
	}
	return bad;
}

static uint32_t texels[TW * TH], want[TW * TH];

/* A client on a cleared opaque black layer. */
static struct client *black_client(void)
{
	struct client *c = client_open(&d);

	if (c)
		client_clear(c, 0xff000000);
	CHECK(c != NULL, "connect");
	return c;
}

static void inline_chunks_draw_their_texels_1to1(void)
{
	struct client *c = black_client();
	struct front f;

	if (!c)
		return;
	random_texels(texels, TW * TH, 1);
	for (int i = 0; i < TW * TH; i++)
		want[i] = premul_ref(texels[i]);
	texture(c, 7, TW, TH, PROTO_TEXEL_ARGB8888);
	/* three bands of rows, the last in two pieces side by side */
	upload(c, 7, 0, 0, TW, 11, texels);
	upload(c, 7, 0, 11, TW, 9, texels);
	upload(c, 7, 0, 20, 17, TH - 20, texels);
	upload(c, 7, 17, 20, TW - 17, TH - 20, texels);
	image_1to1(c, 7);
	if (all_ok(c, "upload and draw") && shown(c, &f) == 0) {
		int bad = image_diffs(&f, want);

		CHECK(bad == 0, "%d pixels are not the texels premultiplied over black", bad);
		front_free(&f);
	}
	client_close(c);
}

static void a_sub_rectangle_replaces_those_texels(void)
{
	struct client *c = black_client();
	static uint32_t patch[TW * TH];
	struct front f;

	if (!c)
		return;
	random_texels(texels, TW * TH, 2);
	random_texels(patch, TW * TH, 3);
	texture(c, 9, TW, TH, PROTO_TEXEL_ARGB8888);
	upload(c, 9, 0, 0, TW, TH, texels);
	upload(c, 9, 13, 4, 9, 21, patch);
	for (int j = 0; j < TH; j++)
		for (int i = 0; i < TW; i++) {
			bool p = i >= 13 && i < 22 && j >= 4 && j < 25;

			want[j * TW + i] = premul_ref(p ? patch[j * TW + i] : texels[j * TW + i]);
		}
	image_1to1(c, 9);
	if (all_ok(c, "upload, patch and draw") && shown(c, &f) == 0) {
		int bad = image_diffs(&f, want);

		CHECK(bad == 0, "%d pixels are not the patched texels", bad);
		front_free(&f);
	}
	/* each way a rectangle can be wrong */
	upload(c, 9, 35, 0, 6, 1, texels);
	refused(c, PROTO_ERR_BAD_VALUE, "texture_data: rectangle outside the texture", "past x");
	texture_data(c, 9, PROTO_TEXEL_ARGB8888, 0, TH, 1, 1, texels, TW);
	refused(c, PROTO_ERR_BAD_VALUE, "texture_data: rectangle outside the texture", "past y");
	texture_data(c, 9, PROTO_TEXEL_A8, 0, 0, 4, 4, texels, TW);
	refused(c, PROTO_ERR_BAD_VALUE, "texture_data: texel format is not the texture's", "format");
	upload(c, 10, 0, 0, 1, 1, texels);
	refused(c, PROTO_ERR_STATE, "texture_data: texture 10 does not exist", "no texture");
	client_close(c);
}

/* Draw a memfd texture 1:1 and compare with want (the inline one's picture). */
static void memfd_draws_as_inline(const char *what, uint32_t format, const void *rows,
				  uint32_t stride, uint64_t offset, unsigned seals)
{
	struct client *c = black_client();
	size_t bytes = (size_t)stride * TH;
	int fd = memfd("rasterd-test-tex", offset + bytes, rows, bytes, offset, seals);
	struct proto_texture_memfd m = {21, TW, TH, format, stride, 0, offset};
	struct front f;

	if (!c || fd < 0) {
		client_close(c);
		return;
	}
	texture_memfd(c, &m, fd);
	close(fd);
	image_1to1(c, 21);
	if (all_ok(c, what) && shown(c, &f) == 0) {
		int bad = image_diffs(&f, want);

		CHECK(bad == 0, "%s: %d pixels differ from the inline texture's", what, bad);
		front_free(&f);
	}
	client_close(c);
}

static void memfd_textures_draw_what_inline_ones_do(void)
{
	static uint32_t premul[TW * TH + 64], straight[TW * TH + 64];
	static uint8_t odd[(TW * 4 + 3) * TH];

	random_texels(texels, TW * TH, 4);
	for (int i = 0; i < TW * TH; i++) {
		uint32_t p = premul_ref(texels[i]);

		want[i] = p;
		premul[i] = (texels[i] & 0xff000000u) | p;
		straight[i] = texels[i];
	}
	memfd_draws_as_inline("premultiplied, in place, sealed", PROTO_TEXEL_ARGB8888_PREMUL,
			      premul, TW * 4, 8192, F_SEAL_SHRINK | F_SEAL_WRITE);
	memfd_draws_as_inline("premultiplied, in place, unsealed for writing",
			      PROTO_TEXEL_ARGB8888_PREMUL, premul, TW * 4, 0, F_SEAL_SHRINK);
	memfd_draws_as_inline("straight, converted", PROTO_TEXEL_ARGB8888, straight, TW * 4, 4100,
			      F_SEAL_SHRINK | F_SEAL_WRITE);
	/* rows 3 bytes apart from a multiple of 4, at an odd offset: converted */
	for (int j = 0; j < TH; j++)
		memcpy(odd + (size_t)j * (TW * 4 + 3), premul + j * TW, TW * 4);
	memfd_draws_as_inline("premultiplied, odd stride and offset: converted",
			      PROTO_TEXEL_ARGB8888_PREMUL, odd, TW * 4 + 3, 1, F_SEAL_SHRINK);
}

/* An unsealed memfd texture follows its client's writes where TEXTURE_DAMAGE names them. */
static void damage_shows_what_the_client_wrote(void)
{
	struct client *c = black_client();
	size_t bytes = (size_t)TW * TH * 4;
	uint32_t *map;
	int fd;
	struct proto_texture_memfd m = {22, TW, TH, PROTO_TEXEL_ARGB8888, TW * 4, 0, 0};
	struct proto_texture_rect dmg = {22, 0, 3, 2, 10, 6};
	struct front f;

	random_texels(texels, TW * TH, 5);
	fd = memfd("rasterd-test-tex", bytes, texels, bytes, 0, F_SEAL_SHRINK);
	map = fd >= 0 ? mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0) : MAP_FAILED;
	if (!c || map == MAP_FAILED) {
		CHECK(0, "setup");
		client_close(c);
		return;
	}
	texture_memfd(c, &m, fd);
	all_ok(c, "a converted memfd texture");
	/* the client writes the whole texture, but names one rectangle only */
	for (int i = 0; i < TW * TH; i++)
		map[i] = 0xff000000u | (uint32_t)(i * 2654435761u >> 8);
	client_send(c, PROTO_TEXTURE_DAMAGE, 0, &dmg, sizeof(dmg), NULL, 0);
	image_1to1(c, 22);
	for (int j = 0; j < TH; j++)
		for (int i = 0; i < TW; i++) {
			bool in = i >= 3 && i < 13 && j >= 2 && j < 8;

			want[j * TW + i] = premul_ref(in ? map[j * TW + i] : texels[j * TW + i]);
		}
	if (all_ok(c, "damage and draw") && shown(c, &f) == 0) {
		int bad = image_diffs(&f, want);

		CHECK(bad == 0, "%d pixels are not the damaged rectangle's new texels or the old", bad);
		front_free(&f);
	}
	dmg.w = TW;
	client_send(c, PROTO_TEXTURE_DAMAGE, 0, &dmg, sizeof(dmg), NULL, 0);
	refused(c, PROTO_ERR_BAD_VALUE, "texture_damage: rectangle outside the texture", "damage");
	texture(c, 23, 4, 4, PROTO_TEXEL_A8);
	dmg = (struct proto_texture_rect){23, 0, 0, 0, 1, 1};
	client_send(c, PROTO_TEXTURE_DAMAGE, 0, &dmg, sizeof(dmg), NULL, 0);
	refused(c, PROTO_ERR_STATE, "texture_damage: texture 23 is not a memfd's", "inline damage");
	upload(c, 22, 0, 0, 1, 1, texels);
	refused(c, PROTO_ERR_STATE, "texture_data: texture 22 is a memfd's", "memfd data");
	munmap(map, bytes);
	close(fd);
	client_close(c);
}

/* A TEXTURE_MEMFD of a TW x TH premultiplied texture with fd: refused with text. */
static void memfd_refused(struct client *c, int fd, uint32_t code, const char *text,
			  const char *what)
{
	struct proto_texture_memfd m = {30, TW, TH, PROTO_TEXEL_ARGB8888_PREMUL, TW * 4, 0, 0};

	texture_memfd(c, &m, fd);
	refused(c, code, text, what);
}

static void descriptors_that_are_not_sealed_memfds_are_refused(void)
{
	struct client *c = client_open(&d);
	size_t bytes = (size_t)TW * TH * 4;
	char path[160];
	int p[2], s[2], fd;

	if (!c) {
		CHECK(0, "connect");
		return;
	}
	fd = memfd("rasterd-test-tex", bytes, NULL, 0, 0, 0);
	memfd_refused(c, fd, PROTO_ERR_BAD_VALUE,
		      "texture_memfd: the memfd is not sealed against shrinking", "unsealed");
	close(fd);
	fd = memfd("rasterd-test-tex", bytes, NULL, 0, 0, F_SEAL_WRITE | F_SEAL_GROW);
	memfd_refused(c, fd, PROTO_ERR_BAD_VALUE,
		      "texture_memfd: the memfd is not sealed against shrinking",
		      "sealed but for shrinking");
	close(fd);
	fd = memfd("rasterd-test-tex", bytes - 1, NULL, 0, 0, F_SEAL_SHRINK);
	memfd_refused(c, fd, PROTO_ERR_BAD_VALUE, "texture_memfd: the memfd is smaller than its rows",
		      "one byte short");
	close(fd);
	if (pipe(p) == 0) {
		memfd_refused(c, p[0], PROTO_ERR_BAD_VALUE,
			      "texture_memfd: the descriptor is not a memfd", "pipe");
		close(p[0]);
		close(p[1]);
	}
	if (socketpair(AF_UNIX, SOCK_STREAM, 0, s) == 0) {
		memfd_refused(c, s[0], PROTO_ERR_BAD_VALUE,
			      "texture_memfd: the descriptor is not a memfd", "socket");
		close(s[0]);
		close(s[1]);
	}
	fd = open("/dev/zero", O_RDONLY | O_CLOEXEC);
	memfd_refused(c, fd, PROTO_ERR_BAD_VALUE, "texture_memfd: the descriptor is not a memfd",
		      "/dev/zero");
	close(fd);
	snprintf(path, sizeof(path), "%s/plain", d.dir);
	fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0600);
	CHECK(fd >= 0 && ftruncate(fd, (off_t)bytes) == 0, "plain file");
	/* on a tmpfs /tmp a plain file has seals to read, none of them F_SEAL_SHRINK */
	memfd_refused(c, fd, PROTO_ERR_BAD_VALUE, "texture_memfd: the ", "plain file");
	close(fd);
	unlink(path);
	memfd_refused(c, -1, PROTO_ERR_BAD_VALUE, "texture_memfd: no descriptor came with it",
		      "no descriptor");
	client_close(c);
}

/* A sealed memfd cannot be shrunk under the daemon, which goes on drawing from it. */
static void a_sealed_memfd_cannot_be_shrunk(void)
{
	struct client *c = black_client();
	size_t bytes = (size_t)TW * TH * 4;
	struct proto_texture_memfd m = {31, TW, TH, PROTO_TEXEL_ARGB8888_PREMUL, TW * 4, 0, 0};
	struct front f;
	int fd;

	random_texels(texels, TW * TH, 6);
	for (int i = 0; i < TW * TH; i++) {
		want[i] = premul_ref(texels[i]);
		texels[i] = (texels[i] & 0xff000000u) | want[i];
	}
	fd = memfd("rasterd-test-tex", bytes, texels, bytes, 0, F_SEAL_SHRINK);
	if (!c || fd < 0)
		return;
	texture_memfd(c, &m, fd);
	all_ok(c, "sealed memfd texture");
	CHECK(ftruncate(fd, 0) < 0 && errno == EPERM, "the client shrank its sealed memfd");
	CHECK(ftruncate(fd, (off_t)bytes / 2) < 0 && errno == EPERM, "the client halved it");
	CHECK(fallocate(fd, FALLOC_FL_PUNCH_HOLE | FALLOC_FL_KEEP_SIZE, 0, (off_t)bytes) == 0,
	      "punching a hole in an unsealed-for-writing memfd");
	for (int i = 0; i < TW * TH; i++)
		want[i] = 0; /* a hole reads as zeros: transparent */
	image_1to1(c, 31);
	if (all_ok(c, "drawn after the attempts") && shown(c, &f) == 0) {
		int bad = image_diffs(&f, want);

		CHECK(bad == 0, "%d pixels are not the hole's transparent texels", bad);
		front_free(&f);
	}
	close(fd);
	client_close(c);
	CHECK(kill(d.pid, 0) == 0, "the daemon is gone");
}

/* Entries of /proc/PID/fd. */
static int count_fds(pid_t pid)
{
	char path[64];
	struct dirent *e;
	DIR *dir;
	int n = 0;

	snprintf(path, sizeof(path), "/proc/%d/fd", (int)pid);
	dir = opendir(path);
	if (!dir)
		return -1;
	while ((e = readdir(dir)))
		n += e->d_name[0] != '.';
	closedir(dir);
	return n;
}

/* Lines of /proc/PID/maps naming what. */
static int count_maps(pid_t pid, const char *what)
{
	char path[64], line[512];
	FILE *f;
	int n = 0;

	snprintf(path, sizeof(path), "/proc/%d/maps", (int)pid);
	f = fopen(path, "r");
	if (!f)
		return -1;
	while (fgets(line, sizeof(line), f))
		n += strstr(line, what) != NULL;
	fclose(f);
	return n;
}

static void passed_descriptors_never_leak(void)
{
	struct client *c = client_open(&d);
	struct proto_sync s = {1};
	int before, during, fds[16], p[2];

	if (!c || pipe(p) < 0) {
		CHECK(0, "setup");
		return;
	}
	all_ok(c, "connected");
	before = count_fds(d.pid);
	for (int i = 0; i < 16; i++)
		fds[i] = p[i % 2];
	/* with messages that take none, up to the bound and past it, and too many at once */
	for (int i = 0; i < 200; i++)
		client_send_fds(c, PROTO_SYNC, &s, sizeof(s), fds, 1 + i % 16);
	all_ok(c, "200 messages with descriptors they do not take");
	during = count_fds(d.pid);
	CHECK(during == before, "%d descriptors open after 200 messages with 1,700 of them, %d before",
	      during, before);
	/* a descriptor that came with a SYNC is not the next TEXTURE_MEMFD's */
	client_send_fds(c, PROTO_SYNC, &s, sizeof(s), fds, 1);
	memfd_refused(c, -1, PROTO_ERR_BAD_VALUE, "texture_memfd: no descriptor came with it",
		      "the SYNC's descriptor taken");
	/* and the connection goes with some still queued */
	for (int i = 0; i < 3; i++)
		client_send_fds(c, PROTO_SYNC, &s, sizeof(s), fds, 4);
	client_close(c);
	close(p[0]);
	close(p[1]);
	c = client_open(&d);
	/* the first client goes in a loop turn after its EOF: wait for it */
	for (int i = 0; i < 200 && count_fds(d.pid) != before; i++)
		usleep(10000);
	CHECK(count_fds(d.pid) == before, "%d descriptors open with one client again, %d before",
	      count_fds(d.pid), before);
	client_close(c);
}

/* VmRSS of pid in KiB, -1 when unreadable. */
static long rss_kib(pid_t pid)
{
	char path[64], line[256];
	long kib = -1;
	FILE *f;

	snprintf(path, sizeof(path), "/proc/%d/status", (int)pid);
	f = fopen(path, "r");
	while (f && fgets(line, sizeof(line), f))
		if (sscanf(line, "VmRSS: %ld", &kib) == 1)
			break;
	if (f)
		fclose(f);
	return kib;
}

static void textures_are_held_to_the_memory_and_count_limits(void)
{
	struct client *c = client_open(&d);
	size_t big = (size_t)4096 * 4096 * 4;
	struct proto_texture_memfd m = {41, 4096, 4096, PROTO_TEXEL_ARGB8888_PREMUL, 4096 * 4, 0, 0};
	int fd;

	if (!c)
		return;
	texture(c, 40, 4096, 4096, PROTO_TEXEL_ARGB8888);
	refused(c, PROTO_ERR_LIMIT, "texture: texture over the per-client memory limit", "64 MiB");
	texture(c, 40, 3000, 3000, PROTO_TEXEL_RGB565);
	all_ok(c, "36 MB");
	texture(c, 42, 3000, 3000, PROTO_TEXEL_RGB565);
	refused(c, PROTO_ERR_LIMIT, "texture: texture over the per-client memory limit",
		"a second 36 MB");
	texture(c, 40, 3000, 3000, PROTO_TEXEL_A8);
	all_ok(c, "36 MB replacing the first");
	/* a mapping counts: a sparse memfd of 64 MiB, sealed */
	fd = memfd("rasterd-test-big", big, NULL, 0, 0, F_SEAL_SHRINK);
	texture_memfd(c, &m, fd);
	refused(c, PROTO_ERR_LIMIT, "texture_memfd: texture over the per-client memory limit",
		"a 64 MiB mapping");
	/* its rows 4 GiB apart, 16,384 of them: 2^46 bytes it does not have */
	m = (struct proto_texture_memfd){41, 1, 16384, PROTO_TEXEL_A8, 0xfffffffcu, 0, 0};
	texture_memfd(c, &m, fd);
	refused(c, PROTO_ERR_BAD_VALUE, "texture_memfd: the memfd is smaller than its rows",
		"a 2^46-byte stride");
	close(fd);
	CHECK(count_maps(d.pid, "rasterd-test-big") == 0, "a refused memfd is mapped");
	client_send(c, PROTO_FREE_TEXTURE, 0, &(struct proto_free_texture){40}, 4, NULL, 0);
	all_ok(c, "freed");
	client_send(c, PROTO_FREE_TEXTURE, 0, &(struct proto_free_texture){40}, 4, NULL, 0);
	refused(c, PROTO_ERR_STATE, "free_texture: texture 40 does not exist", "freed twice");
	for (uint32_t id = 1; id <= 1024; id++)
		texture(c, id, 1, 1, PROTO_TEXEL_A8);
	all_ok(c, "1,024 textures");
	texture(c, 1025, 1, 1, PROTO_TEXEL_A8);
	refused(c, PROTO_ERR_LIMIT, "texture: too many textures (1024 a client)", "the 1,025th");
	texture(c, 512, 2, 2, PROTO_TEXEL_A8);
	all_ok(c, "one of them replaced at the limit");
	client_close(c);
}

#define BIG 2000
#define BIG_ROWS 125 /* 1 MB of texels a TEXTURE_DATA */
static uint32_t big_rows[BIG * BIG_ROWS];

static void textures_go_with_their_client(void)
{
	struct client *c = client_open(&d), *other = client_open(&d);
	size_t bytes = (size_t)TW * TH * 4;
	struct proto_texture_memfd m = {50, TW, TH, PROTO_TEXEL_ARGB8888_PREMUL, TW * 4, 0, 0};
	bool measure = !getenv("RASTERD_WRAPPER") && !TEST_ASAN; /* their allocators keep it */
	long idle, full, after;
	int fd = memfd("rasterd-test-gone", bytes, NULL, 0, 0, F_SEAL_SHRINK | F_SEAL_WRITE);

	if (!c || !other || fd < 0)
		return;
	for (size_t i = 0; i < sizeof(big_rows) / 4; i++)
		big_rows[i] = 0xff000000u | (uint32_t)i;
	idle = rss_kib(d.pid);
	texture_memfd(c, &m, fd);
	texture_memfd(c, &(struct proto_texture_memfd){51, TW, TH, PROTO_TEXEL_ARGB8888_PREMUL,
						       TW * 4, 0, 0},
		      fd);
	close(fd);
	/* 16 MB inline, every texel written (untouched calloc'd pages take no memory) */
	texture(c, 52, BIG, BIG, PROTO_TEXEL_ARGB8888);
	for (uint32_t y = 0; y < BIG; y += BIG_ROWS)
		texture_data(c, 52, PROTO_TEXEL_ARGB8888, 0, y, BIG, BIG_ROWS, big_rows, BIG);
	all_ok(c, "two memfd textures and 16 MB inline");
	full = rss_kib(d.pid);
	CHECK(count_maps(d.pid, "rasterd-test-gone") == 2, "%d mappings of the memfd, 2 wanted",
	      count_maps(d.pid, "rasterd-test-gone"));
	client_send(c, PROTO_FREE_TEXTURE, 0, &(struct proto_free_texture){51}, 4, NULL, 0);
	texture(c, 50, 1, 1, PROTO_TEXEL_A8); /* replaces the other */
	all_ok(c, "one freed, one replaced");
	CHECK(count_maps(d.pid, "rasterd-test-gone") == 0, "%d mappings left after free and replace",
	      count_maps(d.pid, "rasterd-test-gone"));
	client_close(c);
	all_ok(other, "the other client, after the first went");
	after = rss_kib(d.pid);
	CHECK(!measure || (full - idle > 12000 && after - idle < 4000),
	      "RSS %ld KiB idle, %ld with the textures, %ld after their client went", idle, full,
	      after);
	client_close(other);
}

/* Two triangles covering the 1:1 rectangle, u v at its corners. */
static void textured_mesh(struct client *c, bool textured)
{
	struct {
		float x, y, u, v;
	} vtx[4] = {{TX, TY, 0, 0},
		    {TX + TW, TY, 1, 0},
		    {TX + TW, TY + TH, 1, 1},
		    {TX, TY + TH, 0, 1}};
	uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
	struct proto_mesh m = {4, 6, textured ? PROTO_VERTEX_UV : 0, PROTO_TOPO_LIST, 2};
	uint8_t tail[sizeof(vtx) + sizeof(idx)];

	memcpy(tail, vtx, sizeof(vtx));
	memcpy(tail + sizeof(vtx), idx, sizeof(idx));
	if (!textured) { /* x, y only: the same corners, then the indices */
		for (int i = 0; i < 4; i++)
			memcpy(tail + 8 * i, &vtx[i], 8);
		memcpy(tail + 4 * 8, idx, sizeof(idx));
	}
	client_send(c, PROTO_MESH, 0, &m, sizeof(m), tail,
		    textured ? sizeof(tail) : 4 * 8 + sizeof(idx));
}

static void a_textured_mesh_samples_its_texture(void)
{
	struct client *c = black_client();
	struct proto_set_texture st = {60, PROTO_FILTER_NEAREST, PROTO_WRAP_CLAMP, PROTO_WRAP_CLAMP};
	struct front f;

	if (!c)
		return;
	random_texels(texels, TW * TH, 7);
	for (int i = 0; i < TW * TH; i++)
		want[i] = premul_ref(texels[i]);
	client_send(c, PROTO_SET_TEXTURE, 0, &st, sizeof(st), NULL, 0);
	client_send(c, PROTO_SET_AA, 0, &(struct proto_set_aa){PROTO_AA_NONE, 0},
		    sizeof(struct proto_set_aa), NULL, 0);
	textured_mesh(c, true);
	refused(c, PROTO_ERR_STATE, "mesh: texture 60 does not exist", "no texture yet");
	texture(c, 60, TW, TH, PROTO_TEXEL_ARGB8888);
	upload(c, 60, 0, 0, TW, TH, texels);
	/* white vertices leave the texels as they are; texel centres at pixel centres */
	textured_mesh(c, true);
	if (all_ok(c, "textured mesh") && shown(c, &f) == 0) {
		int bad = image_diffs(&f, want);

		CHECK(bad == 0, "%d pixels are not the texels the mesh maps there", bad);
		front_free(&f);
	}
	/* without UV, the bound texture is not used: the white colour fills it */
	client_clear(c, 0xff000000);
	textured_mesh(c, false);
	for (int i = 0; i < TW * TH; i++)
		want[i] = 0xffffff;
	if (all_ok(c, "mesh without UV") && shown(c, &f) == 0) {
		int bad = image_diffs(&f, want);

		CHECK(bad == 0, "%d pixels are not the untextured white mesh's", bad);
		front_free(&f);
	}
	client_close(c);
}

static void images_of_missing_textures_and_bad_quads_are_refused(void)
{
	struct client *c = client_open(&d);
	const float bowtie[8] = {10, 10, 30, 30, 30, 10, 10, 30};
	const float dart[8] = {10, 10, 30, 10, 15, 15, 10, 30};

	if (!c)
		return;
	image_1to1(c, 70);
	refused(c, PROTO_ERR_STATE, "image: texture 70 does not exist", "no texture");
	texture(c, 70, 4, 4, PROTO_TEXEL_RGB565);
	image(c, 70, PROTO_FILTER_BILINEAR, bowtie);
	refused(c, PROTO_ERR_BAD_VALUE, "image: quad not convex", "a bow tie");
	image(c, 70, PROTO_FILTER_BILINEAR, dart);
	refused(c, PROTO_ERR_BAD_VALUE, "image: quad not convex", "a dart");
	client_close(c);
}

/* s over d by op, premultiplied in 0 .. 1, coverage 1: the operator's formula in raster.h. */
static double blend_ref(uint32_t op, double s, double as, double dv, double ad)
{
	switch (op) {
	case PROTO_BLEND_SRC:
		return s;
	case PROTO_BLEND_ADD:
		return fmin(1, s + dv);
	case PROTO_BLEND_MULTIPLY:
		return s * dv + s * (1 - ad) + dv * (1 - as);
	case PROTO_BLEND_SCREEN:
		return s + dv - s * dv;
	case PROTO_BLEND_DST_OUT:
		return dv * (1 - as);
	default:
		return s + dv * (1 - as);
	}
}

static void blend_operators_follow_their_formulas(void)
{
	static const uint32_t ops[] = {PROTO_BLEND_ADD,	   PROTO_BLEND_MULTIPLY, PROTO_BLEND_DST_OUT,
				       PROTO_BLEND_SCREEN, PROTO_BLEND_SRC,	 PROTO_BLEND_SRC_OVER};
	static const uint32_t bgs[] = {0x80c04020, 0xff336699};
	static const uint32_t fgs[] = {0x9020a0f0, 0x40ff8000};

	for (size_t o = 0; o < sizeof(ops) / sizeof(ops[0]); o++) {
		for (size_t k = 0; k < 2; k++) {
			struct client *c = client_open(&d);
			uint32_t bg = bgs[k], fg = fgs[k];
			double ad = (bg >> 24) / 255.0, as = (fg >> 24) / 255.0;
			struct front f;
			int worst = 0;

			if (!c)
				return;
			client_clear(c, bg);
			client_send(c, PROTO_SET_BLEND, 0, &(struct proto_set_blend){ops[o]}, 4, NULL,
				    0);
			client_color(c, fg);
			client_rect(c, 8, 8, 16, 16);
			if (!all_ok(c, "blend") || shown(c, &f) < 0) {
				client_close(c);
				continue;
			}
			for (int sh = 0; sh < 24; sh += 8) {
				/* the layer's pixels as the clear stored them, premultiplied and rounded */
				double dv = floor((bg >> sh & 255) * ad + 0.5) / 255;
				double s = (fg >> sh & 255) / 255.0 * as;
				double r = blend_ref(ops[o], s, as, dv, ad) * 255;
				int in = (int)(f.xrgb[12 * W + 12] >> sh & 255);
				int out = (int)(f.xrgb[30 * W + 30] >> sh & 255);

				worst = (int)fmax(worst, fabs(in - r));
				CHECK(out == (int)(dv * 255 + 0.5), "op %u: outside the rect %d",
				      ops[o], out);
			}
			CHECK(worst <= 1, "op %u, colour %#x over %#x: %d steps from the formula", ops[o],
			      fg, bg, worst);
			/* CLEAR is SRC whatever the operator */
			front_free(&f);
			client_clear(c, 0xff102030);
			if (shown(c, &f) == 0) {
				CHECK((f.xrgb[12 * W + 12] & 0xffffff) == 0x102030,
				      "op %u: a CLEAR shows %#x", ops[o], f.xrgb[12 * W + 12]);
				front_free(&f);
			}
			client_close(c);
		}
	}
}

/*
 * A perspective image over a larger output, trilinear: the daemon cuts it
 * into bands (checked with its cost model) and the picture equals the
 * rasterizer's drawing it at once here, within the rounding at the cut
 * rows (two 8-bit steps, as test_daemon_bands.c allows).
 */
static void an_image_drawn_in_bands_equals_it_drawn_at_once(void)
{
	enum { BW = 1280, BH = 960, SW = 97, SH = 61 };
	struct daemon big;
	static uint32_t tex[SW * SH], ref[BW * BH];
	const float q[8] = {-20, 30, 1300, -5, 1100, 950, 90, 1000};
	struct raster_texture t = {tex, SW, SH, SW, NULL, false};
	struct raster_sampler smp = {&t, RASTER_FILTER_TRILINEAR, RASTER_WRAP_CLAMP,
				     RASTER_WRAP_CLAMP};
	uint32_t *mips = malloc(raster_mipmap_bytes(SW, SH));
	struct raster_surface s = {ref, BW, BH, BW, {0, 0, BW, BH}, NULL};
	struct raster_style st = raster_style_default();
	struct raster_point rq[4];
	struct proto_request req = {.opcode = PROTO_IMAGE};
	struct raster_ctx *ctx = raster_ctx_create();
	static struct band b;
	const char *why = "";
	struct client *c;
	struct front f;
	int bands = 0, bad = 0;

	random_texels(texels, TW * TH, 8);
	for (int i = 0; i < SW * SH; i++)
		tex[i] = ((uint32_t)rand() | 0xff000000u);
	CHECK(mips && raster_mipmap_build(&t, mips, NULL) == 0, "mip levels");
	t.mipmaps = mips;
	req.u.image.i = (struct proto_image){1, PROTO_FILTER_TRILINEAR};
	for (int i = 0; i < 4; i++) {
		req.u.image.q[i] = (struct proto_point64){q[2 * i], q[2 * i + 1]};
		rq[i] = (struct raster_point){q[2 * i], q[2 * i + 1]};
	}
	CHECK(band_plan(&b, &req, &st, &smp, &s, SIZE_MAX, &why) == 0, "refused: %s", why);
	while (band_active(&b) && ++bands)
		band_next(&b);
	CHECK(bands >= 2, "the daemon draws it in %d bands, 2 or more wanted", bands);
	CHECK(ctx && raster_clear(&s, NULL, 0xff000000) == 0 &&
		      raster_draw_image(ctx, &s, &smp, rq, &st) == 0,
	      "reference drawing");
	raster_ctx_destroy(ctx);
	free(mips);
	if (daemon_start(&big, "1280x960", NULL) < 0) {
		CHECK(0, "start the 1280 x 960 daemon");
		return;
	}
	c = client_open(&big);
	if (c) {
		client_clear(c, 0xff000000);
		texture(c, 1, SW, SH, PROTO_TEXEL_ARGB8888_PREMUL);
		for (int y = 0; y < SH; y += 20)
			texture_data(c, 1, PROTO_TEXEL_ARGB8888_PREMUL, 0, (uint32_t)y, SW,
				     y + 20 <= SH ? 20 : SH - (uint32_t)y, tex + y * SW, SW);
		image(c, 1, PROTO_FILTER_TRILINEAR, q);
		if (all_ok(c, "banded image") && client_present_wait(c) && front_read(&big, &f) == 0) {
			for (int i = 0; i < BW * BH; i++)
				bad += pixel_diff(f.xrgb[i], ref[i] & 0xffffff) > 2;
			front_free(&f);
		}
		client_close(c);
	}
	CHECK(c && bad == 0, "%d pixels differ from the image drawn at once beyond rounding", bad);
	CHECK(daemon_stop(&big) == 0, "the 1280 x 960 daemon did not exit cleanly");
}

/* Parts texture_work takes for t's work at BAND_BUDGET each, as the daemon's loop turns do. */
static int parts_of(struct texture *t, bool levels)
{
	int parts = 0;

	while (texture_busy(t, levels) && parts < 100000) {
		texture_work(t, levels, BAND_BUDGET);
		parts++;
	}
	return parts;
}

/*
 * The TW x TH corner of the big texture's texels at (x, y), 1:1 at TX, TY:
 * the pixels that differ from them premultiplied over black.
 */
static int corner_diffs(struct client *c, const uint32_t *big, uint32_t bw, uint32_t bh, uint32_t x,
			uint32_t y)
{
	const float q[8] = {(float)TX - x, (float)TY - y,      (float)TX - x + bw,
			    (float)TY - y, (float)TX - x + bw, (float)TY - y + bh,
			    (float)TX - x, (float)TY - y + bh};
	struct front f;
	int bad = -1;

	client_clear(c, 0xff000000);
	client_send(c, PROTO_SET_CLIP, 0, &(struct proto_set_clip){TX, TY, TW, TH}, 16, NULL, 0);
	image(c, 31, PROTO_FILTER_NEAREST, q);
	client_send(c, PROTO_SET_CLIP, PROTO_CLIP_RESET, &(struct proto_set_clip){0, 0, 0, 0}, 16,
		    NULL, 0);
	for (uint32_t j = 0; j < TH; j++)
		for (uint32_t i = 0; i < TW; i++)
			want[j * TW + i] = premul_ref(big[(size_t)(y + j) * bw + x + i]);
	if (all_ok(c, "1:1 corner") && shown(c, &f) == 0) {
		bad = image_diffs(&f, want);
		front_free(&f);
	}
	return bad;
}

/*
 * A converted memfd texture whose reading the daemon splits over loop
 * turns (counted here with its model), and whose mip levels too: every
 * corner of it drawn 1:1 shows its texels, and drawn minified trilinear
 * over the layer it is what the rasterizer draws from the same texels and
 * levels built at once.
 */
static void a_texture_read_in_parts_draws_all_its_texels(void)
{
	enum { BW = 2049, BH = 1537 };
	size_t bytes = (size_t)BW * BH * 4;
	uint32_t *big = malloc(bytes), ref[W * H];
	struct proto_texture_memfd m = {31, BW, BH, PROTO_TEXEL_ARGB8888, BW * 4, 0, 0};
	const float q[8] = {-3.5f, 2, 61, -1, 66.25f, 47, 1, 44};
	struct raster_point rq[4];
	struct raster_surface s = {ref, W, H, W, {0, 0, W, H}, NULL};
	struct raster_style st = raster_style_default();
	struct raster_ctx *ctx = raster_ctx_create();
	struct client *c = black_client();
	struct texture *t = NULL;
	uint32_t *levels = NULL;
	const char *why = "";
	bool sealed = true;
	int fd = -1, bad = 0;
	struct front f;

	if (big) {
		random_texels(big, (size_t)BW * BH, 11);
		fd = memfd("rasterd-test-big", bytes, big, bytes, 0, F_SEAL_SHRINK);
	}
	if (fd >= 0 && texture_memfd_check(fd, &m, &sealed, &why) == 0)
		t = texture_create_memfd(fd, &m, sealed);
	CHECK(t && parts_of(t, false) >= 3, "its reading is not split into 3 parts or more");
	CHECK(t && texture_mipmaps(t) == 0 && parts_of(t, true) >= 3,
	      "its mip levels are not built in 3 parts or more");
	levels = t ? malloc(raster_mipmap_bytes(BW, BH)) : NULL;
	for (int i = 0; i < 4; i++)
		rq[i] = (struct raster_point){q[2 * i], q[2 * i + 1]};
	if (!c || !t || !levels || !ctx || raster_mipmap_build(&t->tex, levels, NULL) < 0) {
		CHECK(0, "setup");
	} else {
		struct raster_sampler smp = {&t->tex, RASTER_FILTER_TRILINEAR, RASTER_WRAP_CLAMP,
					     RASTER_WRAP_CLAMP};

		t->tex.mipmaps = levels;
		raster_clear(&s, NULL, 0xff000000);
		CHECK(raster_draw_image(ctx, &s, &smp, rq, &st) == 0, "reference drawing");
		texture_memfd(c, &m, fd);
		CHECK(corner_diffs(c, big, BW, BH, BW - TW, BH - TH) == 0 &&
			      corner_diffs(c, big, BW, BH, 0, 0) == 0 &&
			      corner_diffs(c, big, BW, BH, BW - TW, 0) == 0 &&
			      corner_diffs(c, big, BW, BH, 0, BH - TH) == 0,
		      "a corner of the texture read in parts is not its texels");
		client_clear(c, 0xff000000);
		image(c, 31, PROTO_FILTER_TRILINEAR, q);
		if (all_ok(c, "minified trilinear") && shown(c, &f) == 0) {
			for (int i = 0; i < W * H; i++)
				bad += f.xrgb[i] != (ref[i] & 0xffffff);
			front_free(&f);
			CHECK(bad == 0, "%d pixels differ from the levels built at once", bad);
		}
	}
	free(levels);
	texture_destroy(t);
	raster_ctx_destroy(ctx);
	if (fd >= 0)
		close(fd);
	free(big);
	client_close(c);
}

/*
 * Damages that arrive while a big texture's texels are still being read
 * are taken at once, widening what is left to read: the client rewrites
 * the whole memfd right after TEXTURE_MEMFD and names it in many
 * TEXTURE_DAMAGEs; every corner then shows the new texels.
 */
static void damages_during_a_reading_are_all_honoured(void)
{
	enum { BW = 2049, BH = 1537, DAMAGES = 64 };
	size_t bytes = (size_t)BW * BH * 4;
	struct proto_texture_memfd m = {31, BW, BH, PROTO_TEXEL_ARGB8888, BW * 4, 0, 0};
	struct proto_texture_rect all = {31, 0, 0, 0, BW, BH};
	struct client *c = black_client();
	uint32_t *map = MAP_FAILED;
	uint32_t *now = malloc(bytes);
	int fd = -1;

	if (now) {
		random_texels(now, (size_t)BW * BH, 21);
		fd = memfd("rasterd-test-redrawn", bytes, now, bytes, 0, F_SEAL_SHRINK);
	}
	if (fd >= 0)
		map = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
	if (!c || map == MAP_FAILED) {
		CHECK(0, "setup");
	} else {
		texture_memfd(c, &m, fd);
		random_texels(now, (size_t)BW * BH, 22);
		memcpy(map, now, bytes);
		for (int i = 0; i < DAMAGES; i++)
			client_send(c, PROTO_TEXTURE_DAMAGE, 0, &all, sizeof(all), NULL, 0);
		CHECK(corner_diffs(c, now, BW, BH, 0, 0) == 0 &&
			      corner_diffs(c, now, BW, BH, BW - TW, BH - TH) == 0 &&
			      corner_diffs(c, now, BW, BH, BW - TW, 0) == 0 &&
			      corner_diffs(c, now, BW, BH, 0, BH - TH) == 0,
		      "a corner does not show the texels the damages named");
	}
	if (map != MAP_FAILED)
		munmap(map, bytes);
	if (fd >= 0)
		close(fd);
	free(now);
	client_close(c);
}

int main(void)
{
	if (daemon_start(&d, "64x48", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(inline_chunks_draw_their_texels_1to1);
	RUN(a_sub_rectangle_replaces_those_texels);
	RUN(memfd_textures_draw_what_inline_ones_do);
	RUN(damage_shows_what_the_client_wrote);
	RUN(descriptors_that_are_not_sealed_memfds_are_refused);
	RUN(a_sealed_memfd_cannot_be_shrunk);
	RUN(passed_descriptors_never_leak);
	RUN(textures_are_held_to_the_memory_and_count_limits);
	RUN(textures_go_with_their_client);
	RUN(a_textured_mesh_samples_its_texture);
	RUN(images_of_missing_textures_and_bad_quads_are_refused);
	RUN(blend_operators_follow_their_formulas);
	RUN(an_image_drawn_in_bands_equals_it_drawn_at_once);
	RUN(a_texture_read_in_parts_draws_all_its_texels);
	RUN(damages_during_a_reading_are_all_honoured);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
