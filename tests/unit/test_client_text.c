// SPDX-License-Identifier: MIT
/*
 * librasterd's fonts and text against a fake daemon: each call's request,
 * read as bytes and laid against proto.h's structs (and decoded by proto
 * as the daemon would), carries the caller's values; rd_font_data's bytes
 * arrive in a memfd sealed against shrinking, growing and writing, once,
 * with the request's header, and the library keeps no descriptor of it;
 * what the wire cannot carry or the contract refuses is -EINVAL (-EBADF)
 * with nothing sent and no request number used; rd_text_measure waits for
 * its one TEXT_EXTENTS across other events, returns a refusal at once
 * (not again by rd_sync), and breaks on an answer naming another request.
 */
#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/stat.h>

#include "../check.h"
#include "client_peer.h"

static uint32_t buf[PROTO_MAX_MESSAGE / 4];

/* The header of the message last read into buf, and its payload. */
static struct proto_header head(void)
{
	struct proto_header h;

	memcpy(&h, buf, sizeof(h));
	return h;
}

static const uint8_t *payload(void)
{
	return (const uint8_t *)buf + sizeof(struct proto_header);
}

/*
 * Flush, then read the next message whole into buf as bytes (descriptors
 * into fds, NULL: closed): false unless its header is op's, without
 * flags, and proto decodes it as the daemon would, into f->r.
 */
static bool raw_next(struct peer_fixture *f, uint16_t op, struct peer_fds *fds)
{
	const char *why;
	struct proto_header h;

	if (rd_flush(f->c) < 0 || !recv_all(f->peer, buf, sizeof(h), fds))
		return false;
	if (fds)
		fds->with_header = fds->n;
	h = head();
	if (h.size < sizeof(h) || h.size > sizeof(buf) || h.size % 4 ||
	    !recv_all(f->peer, (uint8_t *)buf + sizeof(h), h.size - sizeof(h), fds))
		return false;
	return h.opcode == op && h.flags == 0 &&
	       proto_decode_request(buf, h.size, &f->r, &why) == PROTO_ERR_NONE &&
	       f->r.opcode == op;
}

/* Whether the message in buf is payload_len bytes then tail (len bytes), zero-padded to 4. */
static bool tail_is(size_t payload_len, const void *tail, size_t len)
{
	const uint8_t *t = payload() + payload_len;
	size_t size = head().size;

	if (size != proto_message_size(payload_len, len) || (len && memcmp(t, tail, len)))
		return false;
	for (size_t i = sizeof(struct proto_header) + payload_len + len; i < size; i++)
		if (((const uint8_t *)buf)[i])
			return false;
	return true;
}

static void close_fds(struct peer_fds *fds)
{
	for (int i = 0; i < fds->n && i < PEER_MAX_FDS; i++)
		close(fds->v[i]);
	*fds = (struct peer_fds){0};
}

/* Descriptors this process has open. */
static int open_fds(void)
{
	DIR *d = opendir("/proc/self/fd");
	int n = 0;

	if (!d)
		return -1;
	while (readdir(d))
		n++;
	closedir(d);
	return n;
}

static void test_font_open_match_close_bytes(void)
{
	static const char path[] = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
	static const char pattern[] = "DejaVu Sans:bold";
	static char longest[RD_MAX_FONT_NAME + 1];
	struct proto_font_open o;
	struct proto_font_close cl;
	struct peer_fixture f;
	uint32_t before;

	CHECK(fixture_start(&f), "fixture");
	if (!f.c)
		return;
	before = rd_last_request(f.c);
	CHECK(rd_font_open(f.c, 7, path, 2) == 0 && raw_next(&f, PROTO_FONT_OPEN, NULL), "open");
	memcpy(&o, payload(), sizeof(o));
	CHECK(o.id == 7 && o.kind == PROTO_FONT_FILE && o.index == 2 && o.len == strlen(path) &&
		      tail_is(sizeof(o), path, strlen(path)),
	      "FONT_OPEN of a file: id, kind, index, len, the path without NUL, padding zero");
	CHECK(f.r.u.font_open.f.id == 7 && f.r.u.font_open.f.len == strlen(path) &&
		      !memcmp(f.r.u.font_open.name, path, strlen(path)),
	      "decoded as sent");
	CHECK(rd_font_match(f.c, 0xffffffffu, pattern) == 0 && raw_next(&f, PROTO_FONT_OPEN, NULL),
	      "match");
	memcpy(&o, payload(), sizeof(o));
	CHECK(o.id == 0xffffffffu && o.kind == PROTO_FONT_PATTERN && o.index == 0 &&
		      o.len == strlen(pattern) && tail_is(sizeof(o), pattern, strlen(pattern)),
	      "FONT_OPEN of a pattern");
	memset(longest, 'a', RD_MAX_FONT_NAME);
	longest[0] = '/';
	CHECK(rd_font_open(f.c, 1, longest, 0) == 0 && raw_next(&f, PROTO_FONT_OPEN, NULL) &&
		      tail_is(sizeof(o), longest, RD_MAX_FONT_NAME),
	      "a path of RD_MAX_FONT_NAME bytes");
	CHECK(rd_font_match(f.c, 1, longest + 1) == 0 && raw_next(&f, PROTO_FONT_OPEN, NULL) &&
		      tail_is(sizeof(o), longest + 1, RD_MAX_FONT_NAME - 1),
	      "a pattern needs no slash");
	CHECK(rd_font_close(f.c, 9) == 0 && raw_next(&f, PROTO_FONT_CLOSE, NULL), "close");
	memcpy(&cl, payload(), sizeof(cl));
	CHECK(cl.id == 9 && head().size == 8 + sizeof(cl), "FONT_CLOSE of id 9");
	CHECK(rd_last_request(f.c) == before + 5, "one number each: %u",
	      rd_last_request(f.c) - before);
	fixture_stop(&f);
}

/* A test's own bytes: splitmix64 from seed. */
static void fill(uint8_t *p, size_t n, uint64_t seed)
{
	for (size_t i = 0; i < n; i++) {
		uint64_t z = (seed += 0x9e3779b97f4a7c15u);

		z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
		z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
		p[i] = (uint8_t)(z ^ (z >> 31));
	}
}

/* Whether fd holds exactly the n bytes of want. */
static bool holds(int fd, const uint8_t *want, size_t n)
{
	struct stat st;
	uint8_t *got;
	bool same;

	if (fstat(fd, &st) < 0 || (size_t)st.st_size != n)
		return false;
	got = malloc(n);
	same = got && pread(fd, got, n, 0) == (ssize_t)n && !memcmp(got, want, n);
	free(got);
	return same;
}

/*
 * rd_font_data: one FONT_MEMFD with offset 0 and the length, one memfd
 * with its header holding the bytes, sealed so that neither side can
 * change it; the library's own descriptor is closed (none more open).
 */
static void test_font_data_is_a_sealed_memfd(void)
{
	const size_t n = 300001;
	uint8_t *bytes = malloc(n);
	struct proto_font_memfd m;
	struct peer_fds fds = {0};
	struct peer_fixture f;
	int fds_before, seals;

	CHECK(bytes && fixture_start(&f), "setup");
	if (!bytes || !f.c) {
		free(bytes);
		return;
	}
	fill(bytes, n, 14);
	fds_before = open_fds();
	CHECK(rd_font_data(f.c, 5, bytes, n, 3) == 0, "queued");
	CHECK(open_fds() == fds_before, "no descriptor left open by the library");
	CHECK(raw_next(&f, PROTO_FONT_MEMFD, &fds), "FONT_MEMFD");
	memcpy(&m, payload(), sizeof(m));
	CHECK(m.id == 5 && m.index == 3 && m.offset == 0 && m.length == n &&
		      head().size == 8 + sizeof(m),
	      "id, index, offset 0, length %llu", (unsigned long long)m.length);
	CHECK(fds.n == 1 && fds.with_header == 1, "%d descriptors, %d with the header", fds.n,
	      fds.with_header);
	if (fds.n == 1) {
		seals = fcntl(fds.v[0], F_GET_SEALS);
		CHECK(seals >= 0 && (seals & (F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE)) ==
					    (F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE),
		      "sealed against shrink, grow and write: 0x%x", seals);
		CHECK(holds(fds.v[0], bytes, n), "the memfd holds the bytes, no more");
		CHECK(pwrite(fds.v[0], "x", 1, 0) < 0 && ftruncate(fds.v[0], 1) < 0 &&
			      mmap(NULL, n, PROT_WRITE, MAP_SHARED, fds.v[0], 0) == MAP_FAILED,
		      "the daemon's end cannot change it either");
	}
	close_fds(&fds);
	fixture_stop(&f);
	free(bytes);
}

/* rd_font_memfd: the caller's offset and length, a descriptor of the caller's file, kept open. */
static void test_font_memfd_passes_the_callers_file(void)
{
	struct proto_font_memfd m;
	struct peer_fds fds = {0};
	struct peer_fixture f;
	struct stat a, b;
	int fd = memfd_create("font", MFD_CLOEXEC | MFD_ALLOW_SEALING);

	CHECK(fd >= 0 && fixture_start(&f), "setup");
	if (fd < 0 || !f.c)
		goto out;
	CHECK(rd_set_color(f.c, 1) == 0 &&
		      rd_font_memfd(f.c, 4, fd, 1ull << 40, RD_MAX_FONT_BYTES, 0xfffffffeu) == 0,
	      "queued: the largest length, an offset the daemon is to judge");
	CHECK(raw_next(&f, PROTO_SET_COLOR, &fds) && fds.n == 0, "what was queued before goes first");
	CHECK(raw_next(&f, PROTO_FONT_MEMFD, &fds), "FONT_MEMFD");
	memcpy(&m, payload(), sizeof(m));
	CHECK(m.id == 4 && m.index == 0xfffffffeu && m.offset == 1ull << 40 &&
		      m.length == RD_MAX_FONT_BYTES,
	      "the caller's values");
	CHECK(fds.n == 1 && fds.v[0] != fd && fstat(fds.v[0], &a) == 0 && fstat(fd, &b) == 0 &&
		      a.st_ino == b.st_ino && a.st_dev == b.st_dev,
	      "a descriptor of the caller's memfd");
	CHECK(fcntl(fd, F_GETFD) >= 0, "the caller's descriptor stays open");
	close_fds(&fds);
	fixture_stop(&f);
out:
	if (fd >= 0)
		close(fd);
}

/* A style with every field other than the default. */
static struct rd_text_style odd_style(void)
{
	return (struct rd_text_style){
		.font = 3,
		.fallback = 4,
		.size = 12.25,
		.m = {0.8660254037844387, -0.5, 0.5, 0.8660254037844387},
		.align = RD_ALIGN_RIGHT,
		.baseline = RD_BASELINE_BOTTOM,
		.direction = RD_DIR_RTL,
		.hinting = RD_HINT_LIGHT,
		.language = "zh-Hant",
	};
}

/* Whether the TEXT(_MEASURE) in buf carries x, y, s, token and utf8 (len bytes). */
static bool text_is(double x, double y, const struct rd_text_style *s, uint32_t token,
		    const char *utf8, size_t len)
{
	struct proto_text t;
	char lang[PROTO_TEXT_LANGUAGE] = {0};

	memcpy(&t, payload(), sizeof(t));
	if (s->language)
		memcpy(lang, s->language, strlen(s->language));
	return t.font == s->font && t.fallback == s->fallback && t.size == s->size && t.x == x &&
	       t.y == y && !memcmp(t.m, s->m, sizeof(t.m)) && t.align == (uint32_t)s->align &&
	       t.baseline == (uint32_t)s->baseline && t.direction == (uint32_t)s->direction &&
	       t.hinting == (uint32_t)s->hinting && !memcmp(t.language, lang, sizeof(lang)) &&
	       t.token == token && t.len == len && tail_is(sizeof(t), utf8, len);
}

static void test_text_bytes(void)
{
	static char big[RD_MAX_TEXT];
	static const char arabic[] = "\xd8\xb3\xd9\x84\xd8\xa7\xd9\x85"; /* salaam */
	static const char odd[] = "a\0b\xff\xc3"; /* NUL, a stray byte, a cut sequence */
	struct rd_text_style s = odd_style(), d = rd_text_style_default(2);
	struct peer_fixture f;
	uint32_t before;

	CHECK(fixture_start(&f), "fixture");
	if (!f.c)
		return;
	CHECK(d.font == 2 && d.fallback == 0 && d.size == 16 && d.m[0] == 1 && d.m[1] == 0 &&
		      d.m[2] == 0 && d.m[3] == 1 && d.align == RD_ALIGN_START &&
		      d.baseline == RD_BASELINE_ALPHABETIC && d.direction == RD_DIR_AUTO &&
		      d.hinting == RD_HINT_NONE && !d.language,
	      "the default style");
	before = rd_last_request(f.c);
	CHECK(rd_text(f.c, 10.5, -3e9, arabic, 8, &s) == 0 && raw_next(&f, PROTO_TEXT, NULL) &&
		      text_is(10.5, -3e9, &s, 0, arabic, 8),
	      "TEXT: every field, token 0, the UTF-8 as given");
	CHECK(rd_text(f.c, 1, 2, "Hi", 2, &d) == 0 && raw_next(&f, PROTO_TEXT, NULL) &&
		      text_is(1, 2, &d, 0, "Hi", 2),
	      "the default style: no language, all zero");
	CHECK(rd_text(f.c, 0, 0, NULL, 0, &d) == 0 && raw_next(&f, PROTO_TEXT, NULL) &&
		      text_is(0, 0, &d, 0, NULL, 0) && head().size == 8 + 96,
	      "no text: NULL with length 0");
	CHECK(rd_text(f.c, 0, 0, odd, 5, &d) == 0 && rd_flush(f.c) == 0 &&
		      recv_all(f.peer, buf, 8 + 96 + 8, NULL) && text_is(0, 0, &d, 0, odd, 5),
	      "bytes that are not UTF-8 are sent as they are: the daemon's to refuse");
	memset(big, 'x', sizeof(big));
	CHECK(rd_text(f.c, 0, 0, big, sizeof(big), &s) == 0 && raw_next(&f, PROTO_TEXT, NULL) &&
		      text_is(0, 0, &s, 0, big, sizeof(big)),
	      "RD_MAX_TEXT bytes in one request");
	s.size = 1e6;
	s.fallback = 0;
	CHECK(rd_text(f.c, 0, 0, "A", 1, &s) == 0 && rd_flush(f.c) == 0 &&
		      recv_all(f.peer, buf, 8 + 96 + 4, NULL) && text_is(0, 0, &s, 0, "A", 1),
	      "a size past RD_MAX_TEXT_SIZE is the daemon's to refuse");
	CHECK(rd_last_request(f.c) == before + 6, "one number each");
	fixture_stop(&f);
}

/* Every argument rd_text() refuses, for rd_text (measure false) or rd_text_measure. */
static void refusals(struct rd_conn *c, bool measure)
{
	static char big[RD_MAX_TEXT + 1];
	struct rd_text_style good = rd_text_style_default(1), s;
	struct rd_text_extents e;
	const double bad[] = {NAN, INFINITY, -INFINITY};
	const char *what = measure ? "measure" : "text";
#define TRY(x, y, utf8, len, style) \
	(measure ? rd_text_measure(c, x, y, utf8, len, style, &e, NULL) \
		 : rd_text(c, x, y, utf8, len, style))

	CHECK(TRY(0, 0, "a", 1, NULL) == -EINVAL, "%s: NULL style", what);
	CHECK(TRY(0, 0, NULL, 1, &good) == -EINVAL, "%s: NULL text of 1 byte", what);
	CHECK(TRY(0, 0, big, sizeof(big), &good) == -EINVAL, "%s: RD_MAX_TEXT + 1 bytes", what);
	CHECK(TRY(0, 0, big, SIZE_MAX, &good) == -EINVAL, "%s: SIZE_MAX bytes", what);
	s = good;
	s.font = 0;
	CHECK(TRY(0, 0, "a", 1, &s) == -EINVAL, "%s: font 0", what);
	for (int i = 0; i < 5; i++) {
		s = good;
		s.size = (const double[]){0, -0.0, -1, NAN, INFINITY}[i];
		CHECK(TRY(0, 0, "a", 1, &s) == -EINVAL, "%s: size %g", what, s.size);
	}
	for (int i = 0; i < 3; i++) {
		CHECK(TRY(bad[i], 0, "a", 1, &good) == -EINVAL, "%s: x %g", what, bad[i]);
		CHECK(TRY(0, bad[i], "a", 1, &good) == -EINVAL, "%s: y %g", what, bad[i]);
		for (int k = 0; k < 4; k++) {
			s = good;
			s.m[k] = bad[i];
			CHECK(TRY(0, 0, "a", 1, &s) == -EINVAL, "%s: m[%d] %g", what, k, bad[i]);
		}
	}
	s = good;
	s.align = (enum rd_text_align)(RD_ALIGN_RIGHT + 1);
	CHECK(TRY(0, 0, "a", 1, &s) == -EINVAL, "%s: align past right", what);
	s = good;
	s.align = (enum rd_text_align)-1;
	CHECK(TRY(0, 0, "a", 1, &s) == -EINVAL, "%s: align -1", what);
	s = good;
	s.baseline = (enum rd_text_baseline)(RD_BASELINE_BOTTOM + 1);
	CHECK(TRY(0, 0, "a", 1, &s) == -EINVAL, "%s: baseline past bottom", what);
	s = good;
	s.direction = (enum rd_text_direction)(RD_DIR_RTL + 1);
	CHECK(TRY(0, 0, "a", 1, &s) == -EINVAL, "%s: direction past rtl", what);
	s = good;
	s.hinting = (enum rd_text_hinting)(RD_HINT_LIGHT + 1);
	CHECK(TRY(0, 0, "a", 1, &s) == -EINVAL, "%s: hinting past light", what);
	s = good;
	s.language = "zh-Hants";
	CHECK(TRY(0, 0, "a", 1, &s) == -EINVAL, "%s: a language of 8 bytes", what);
#undef TRY
}

static void test_what_the_wire_cannot_carry_is_einval(void)
{
	static char longest[RD_MAX_FONT_NAME + 2];
	const uint8_t byte = 0;
	struct rd_text_style good = rd_text_style_default(1);
	struct rd_text_extents e;
	struct rd_error why;
	struct peer_fixture f;
	uint32_t before;
	int fd = memfd_create("font", MFD_CLOEXEC);

	CHECK(fd >= 0 && fixture_start(&f), "fixture");
	if (fd < 0 || !f.c)
		goto out;
	memset(longest, 'a', RD_MAX_FONT_NAME + 1);
	longest[0] = '/';
	before = rd_last_request(f.c);
	CHECK(rd_font_open(f.c, 0, "/f.ttf", 0) == -EINVAL, "open id 0");
	CHECK(rd_font_open(f.c, 1, NULL, 0) == -EINVAL, "open NULL");
	CHECK(rd_font_open(f.c, 1, "", 0) == -EINVAL, "open empty");
	CHECK(rd_font_open(f.c, 1, "fonts/f.ttf", 0) == -EINVAL, "a relative path");
	CHECK(rd_font_open(f.c, 1, longest, 0) == -EINVAL, "a path of RD_MAX_FONT_NAME + 1");
	CHECK(rd_font_match(f.c, 0, "Sans") == -EINVAL, "match id 0");
	CHECK(rd_font_match(f.c, 1, NULL) == -EINVAL, "match NULL");
	CHECK(rd_font_match(f.c, 1, "") == -EINVAL, "match empty");
	CHECK(rd_font_match(f.c, 1, longest) == -EINVAL, "match RD_MAX_FONT_NAME + 1");
	CHECK(rd_font_data(f.c, 0, &byte, 1, 0) == -EINVAL, "data id 0");
	CHECK(rd_font_data(f.c, 1, NULL, 1, 0) == -EINVAL, "data NULL");
	CHECK(rd_font_data(f.c, 1, &byte, 0, 0) == -EINVAL, "data of 0 bytes");
	CHECK(rd_font_data(f.c, 1, &byte, (size_t)RD_MAX_FONT_BYTES + 1, 0) == -EINVAL,
	      "data of RD_MAX_FONT_BYTES + 1 (refused before it is read)");
	CHECK(rd_font_memfd(f.c, 0, fd, 0, 1, 0) == -EINVAL, "memfd id 0");
	CHECK(rd_font_memfd(f.c, 1, -1, 0, 1, 0) == -EINVAL, "memfd fd -1");
	CHECK(rd_font_memfd(f.c, 1, fd, 0, 0, 0) == -EINVAL, "memfd length 0");
	CHECK(rd_font_memfd(f.c, 1, fd, 0, (uint64_t)RD_MAX_FONT_BYTES + 1, 0) == -EINVAL,
	      "memfd length RD_MAX_FONT_BYTES + 1");
	CHECK(rd_font_memfd(f.c, 1, fd, 0, UINT64_MAX, 0) == -EINVAL, "memfd length 2^64 - 1");
	CHECK(rd_font_memfd(f.c, 1, 1000, 0, 1, 0) == -EBADF, "a descriptor that is not open");
	CHECK(rd_font_close(f.c, 0) == -EINVAL, "close id 0");
	refusals(f.c, false);
	refusals(f.c, true);
	memset(&e, 0xa5, sizeof(e));
	CHECK(rd_text_measure(f.c, 0, 0, "a", 1, &good, NULL, NULL) == -EINVAL, "measure NULL out");
	memset(&why, 0xa5, sizeof(why));
	CHECK(rd_text_measure(f.c, NAN, 0, "a", 1, &good, &e, &why) == -EINVAL && e.glyphs == 0 &&
		      why.request == 0 && why.code == 0 && why.message[0] == '\0' &&
		      e.advance_x == 0 && e.ink_x1 == 0 && e.line_gap == 0,
	      "measure refused: out all 0");
	CHECK(rd_last_request(f.c) == before, "no request numbers used: %u",
	      rd_last_request(f.c) - before);
	CHECK(rd_flush(f.c) == 0 && peer_pending(f.peer) == 0, "nothing written");
	CHECK(rd_font_close(f.c, 1) == 0 && rd_last_request(f.c) == before + 1,
	      "the connection still works");
	fixture_stop(&f);
out:
	if (fd >= 0)
		close(fd);
}

static struct proto_text_extents extents_for(uint32_t token)
{
	return (struct proto_text_extents){
		.token = token,
		.glyphs = 11,
		.advance_x = 97.625,
		.advance_y = -1.0 / 3,
		.ink_x0 = 1.5,
		.ink_y0 = -12.75,
		.ink_x1 = 96.0078125,
		.ink_y1 = 3.25,
		.ascent = 14.84,
		.descent = 3.77,
		.line_gap = 0.1,
	};
}

static void send_sync_done(int peer, uint32_t token)
{
	struct proto_sync_done s = {token};

	peer_send(peer, PROTO_SYNC_DONE, 0, &s, sizeof(s), NULL, 0);
}

/*
 * The answer, after a refusal of an earlier rd_text and a PRESENTED: every
 * field as sent; the request is TEXT_MEASURE with its number as token;
 * the earlier refusal is rd_sync's.
 */
static void test_measure_waits_for_its_answer(void)
{
	struct rd_text_style s = odd_style();
	struct proto_error_event err = {0, PROTO_ERR_STATE, 13};
	struct proto_presented p = {1, 0, 1, 5};
	struct proto_text_extents d;
	struct rd_text_extents e;
	struct rd_error why;
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	CHECK(rd_text(f.c, 1, 1, "x", 1, &s) == 0 && rd_present(f.c) == 1, "text, present");
	err.request = rd_last_request(f.c) - 1;
	d = extents_for(rd_last_request(f.c) + 1);
	peer_send(f.peer, PROTO_ERROR, 0, &err, sizeof(err), "font not open", 13);
	peer_send(f.peer, PROTO_PRESENTED, 0, &p, sizeof(p), NULL, 0);
	peer_send(f.peer, PROTO_TEXT_EXTENTS, 0, &d, sizeof(d), NULL, 0);
	CHECK(rd_text_measure(f.c, -4, 8.5, "\xd8\xb3", 2, &s, &e, NULL) == 0, "answered");
	CHECK(e.advance_x == d.advance_x && e.advance_y == d.advance_y && e.ink_x0 == d.ink_x0 &&
		      e.ink_y0 == d.ink_y0 && e.ink_x1 == d.ink_x1 && e.ink_y1 == d.ink_y1 &&
		      e.ascent == d.ascent && e.descent == d.descent && e.line_gap == d.line_gap &&
		      e.glyphs == d.glyphs,
	      "every field as sent");
	CHECK(rd_presented(f.c, NULL) == 1, "the PRESENTED met meanwhile is handled");
	CHECK(raw_next(&f, PROTO_TEXT, NULL) && raw_next(&f, PROTO_PRESENT, NULL) &&
		      raw_next(&f, PROTO_TEXT_MEASURE, NULL) &&
		      text_is(-4, 8.5, &s, rd_last_request(f.c), "\xd8\xb3", 2),
	      "TEXT_MEASURE with its request number as token");
	send_sync_done(f.peer, rd_last_request(f.c) + 1);
	CHECK(rd_sync(f.c, &why) == -EBADFD && why.request == err.request &&
		      !strcmp(why.message, "font not open"),
	      "the earlier refusal is rd_sync's");
	fixture_stop(&f);
}

/* A refusal of the measure: its errno at once, its words in no one's error, out zeroed, not again. */
static void test_measure_refused(void)
{
	struct rd_text_style s = rd_text_style_default(9);
	struct proto_error_event err = {2, PROTO_ERR_BAD_VALUE, 27};
	struct rd_text_extents e;
	struct rd_error why;
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	memset(&e, 0xa5, sizeof(e));
	peer_send(f.peer, PROTO_ERROR, 0, &err, sizeof(err), "invalid UTF-8 at byte 1 xxx", 27);
	CHECK(rd_text_measure(f.c, 0, 0, "a\xff", 2, &s, &e, &why) == -EINVAL, "refusal returned");
	CHECK(why.request == 2 && why.code == RD_REFUSED_VALUE &&
		      !strcmp(why.message, "invalid UTF-8 at byte 1 xxx"),
	      "described: request %u, code %u, '%s'", why.request, why.code, why.message);
	CHECK(e.glyphs == 0 && e.advance_x == 0 && e.ink_y1 == 0 && e.ascent == 0,
	      "extents zeroed");
	send_sync_done(f.peer, 3);
	CHECK(rd_sync(f.c, NULL) == 0, "and not again by rd_sync");
	err = (struct proto_error_event){4, PROTO_ERR_BAD_OPCODE, 6};
	peer_send(f.peer, PROTO_ERROR, 0, &err, sizeof(err), "opcode", 6);
	CHECK(rd_text_measure(f.c, 0, 0, "a", 1, &s, &e, NULL) == -EOPNOTSUPP,
	      "a daemon without text: -EOPNOTSUPP");
	fixture_stop(&f);
}

/* An answer for another request, or one nobody asked for, breaks the connection. */
static void test_measure_broken_answers_are_fatal(void)
{
	struct rd_text_style s = rd_text_style_default(1);
	struct proto_text_extents d = extents_for(7);
	struct rd_text_extents e;
	struct rd_error why;
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	peer_send(f.peer, PROTO_TEXT_EXTENTS, 0, &d, sizeof(d), NULL, 0);
	memset(&why, 0xa5, sizeof(why));
	CHECK(rd_text_measure(f.c, 0, 0, "a", 1, &s, &e, &why) == -EPROTO && e.glyphs == 0 &&
		      why.request == 0,
	      "another token");
	CHECK(rd_text(f.c, 0, 0, "a", 1, &s) == -EPROTO && rd_font_close(f.c, 1) == -EPROTO &&
		      rd_text_measure(f.c, 0, 0, "a", 1, &s, &e, NULL) == -EPROTO,
	      "sticky");
	fixture_stop(&f);
	if (!fixture_start(&f))
		return;
	d = extents_for(2);
	peer_send(f.peer, PROTO_TEXT_EXTENTS, 0, &d, sizeof(d), NULL, 0);
	CHECK(rd_dispatch(f.c) == -EPROTO, "unasked for");
	fixture_stop(&f);
}

int main(void)
{
	RUN(test_font_open_match_close_bytes);
	RUN(test_font_data_is_a_sealed_memfd);
	RUN(test_font_memfd_passes_the_callers_file);
	RUN(test_text_bytes);
	RUN(test_what_the_wire_cannot_carry_is_einval);
	RUN(test_measure_waits_for_its_answer);
	RUN(test_measure_refused);
	RUN(test_measure_broken_answers_are_fatal);
	return check_done();
}
