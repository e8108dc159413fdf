/* SPDX-License-Identifier: MIT */
/*
 * The backends' argument grammars (backends/spec.h), without devices: the
 * defaults, every word of mem[:WxH][:FORMAT][,file=PATH][,dither],
 * drm[:DEVICE][:CONNECTOR][:WxH[@HZ]][,rgb565|,xrgb8888][,nodither] and
 * fbdev[:/dev/fbN][,nopan][,nodither] in any order,
 * gud[:VID:PID|:BUS.ADDR][,nolz4][,format=NAME][,WxH], and bad words refused
 * with -EINVAL and a logged line that names them.
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "../check.h"
#include "backends/gud_wire.h"
#include "backends/spec.h"
#include "proto.h"

static bool same(const char *a, const char *b)
{
	return a && b ? strcmp(a, b) == 0 : a == b;
}

/* What the log said while parse ran (stderr captured). */
struct logged {
	int ret;
	char text[1024];
};

#define CAPTURE(out, call)                                                                         \
	do {                                                                                       \
		FILE *f_ = tmpfile();                                                              \
		int saved_ = dup(2);                                                               \
		size_t n_;                                                                         \
                                                                                                   \
		fflush(stderr);                                                                    \
		dup2(fileno(f_), 2);                                                               \
		(out).ret = (call);                                                                \
		fflush(stderr);                                                                    \
		dup2(saved_, 2);                                                                   \
		close(saved_);                                                                     \
		rewind(f_);                                                                        \
		n_ = fread((out).text, 1, sizeof((out).text) - 1, f_);                             \
		(out).text[n_] = '\0';                                                             \
		fclose(f_);                                                                        \
	} while (0)

static void mem_defaults_are_an_800x480_xrgb8888_panel(void)
{
	const char *texts[] = {NULL, "", ":", ",", "::,"};

	for (size_t i = 0; i < sizeof(texts) / sizeof(texts[0]); i++) {
		struct mem_spec m;

		CHECK(spec_parse_mem(texts[i], &m) == 0, "'%s'", texts[i] ? texts[i] : "(none)");
		CHECK(m.width == 800 && m.height == 480, "size %ux%u", m.width, m.height);
		CHECK(m.format == PROTO_FORMAT_XRGB8888, "format %u", m.format);
		CHECK(same(m.path, MEM_DEFAULT_FILE), "path %s", m.path);
		CHECK(!m.dither, "no dithering");
		spec_finish_mem(&m);
	}
}

static void mem_takes_size_format_file_and_dither(void)
{
	struct mem_spec m;

	CHECK(spec_parse_mem("320x240:rgb565,file=/tmp/a.mem,dither", &m) == 0, "parse");
	CHECK(m.width == 320 && m.height == 240, "size %ux%u", m.width, m.height);
	CHECK(m.format == PROTO_FORMAT_RGB565, "format %u", m.format);
	CHECK(same(m.path, "/tmp/a.mem"), "path %s", m.path);
	CHECK(m.dither, "dithering");
	spec_finish_mem(&m);

	/* Positional words in either order; the last file= wins. */
	CHECK(spec_parse_mem("bgr565:16384x1,file=a,file=b", &m) == 0, "parse");
	CHECK(m.width == 16384 && m.height == 1, "size %ux%u", m.width, m.height);
	CHECK(m.format == PROTO_FORMAT_BGR565, "format %u", m.format);
	CHECK(same(m.path, "b"), "path %s", m.path);
	spec_finish_mem(&m);
}

static void mem_refuses_bad_words_naming_them(void)
{
	static const struct {
		const char *args, *word;
	} bad[] = {
		{"0x480", "'0x480'"},
		{"800x0", "'800x0'"},
		{"16385x10", "'16385x10'"},
		{"800x480x", "'800x480x'"},
		{"rgb666", "'rgb666'"},
		{",file=", "'file='"},
		{"file=/tmp/a", "'file=/tmp/a'"},
		{",xrgb8888", "'xrgb8888'"},
		{"800x480,dither,640x480", "'640x480'"},
	};

	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		struct mem_spec m;
		struct logged log;

		CAPTURE(log, spec_parse_mem(bad[i].args, &m));
		CHECK(log.ret == -EINVAL, "'%s' gives %d", bad[i].args, log.ret);
		CHECK(strstr(log.text, "mem backend: bad argument") &&
			      strstr(log.text, bad[i].word),
		      "'%s' logs '%s'", bad[i].args, log.text);
		spec_finish_mem(&m);
	}
}

static void drm_defaults_choose_card0_and_its_preferred_mode(void)
{
	struct drm_spec d;

	CHECK(spec_parse_drm(NULL, &d) == 0, "parse");
	CHECK(same(d.device, DRM_DEFAULT_DEVICE), "device %s", d.device);
	CHECK(!d.connector, "first connected connector");
	CHECK(d.width == 0 && d.height == 0 && d.hz == 0, "preferred mode");
	CHECK(d.format == 0 && d.dither, "format chosen, dithered");
	spec_finish_drm(&d);
}

static void drm_takes_device_connector_mode_and_options(void)
{
	struct drm_spec d;

	CHECK(spec_parse_drm("/dev/dri/card1:Virtual-1:1024x768@60,rgb565,nodither", &d) == 0,
	      "parse");
	CHECK(same(d.device, "/dev/dri/card1"), "device %s", d.device);
	CHECK(same(d.connector, "Virtual-1"), "connector %s", d.connector);
	CHECK(d.width == 1024 && d.height == 768 && d.hz == 60, "mode %ux%u@%u", d.width, d.height,
	      d.hz);
	CHECK(d.format == PROTO_FORMAT_RGB565 && !d.dither, "rgb565 undithered");
	spec_finish_drm(&d);

	CHECK(spec_parse_drm("800x600:HDMI-A-1,xrgb8888", &d) == 0, "parse");
	CHECK(same(d.device, DRM_DEFAULT_DEVICE), "device %s", d.device);
	CHECK(same(d.connector, "HDMI-A-1"), "connector %s", d.connector);
	CHECK(d.width == 800 && d.height == 600 && d.hz == 0, "mode %ux%u@%u", d.width, d.height,
	      d.hz);
	CHECK(d.format == PROTO_FORMAT_XRGB8888, "format %u", d.format);
	spec_finish_drm(&d);

	/* A word that is no mode (no rate after '@', a zero side) names a connector. */
	CHECK(spec_parse_drm("640x480@", &d) == 0 && same(d.connector, "640x480@") && !d.width,
	      "'640x480@' is a connector name");
	spec_finish_drm(&d);
}

static void drm_refuses_unknown_options_naming_them(void)
{
	const char *bad[] = {",bgr565", "/dev/dri/card0,dither", ",nodither,/dev/dri/card1"};

	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		struct drm_spec d;
		struct logged log;
		const char *word = strrchr(bad[i], ',') + 1;

		CAPTURE(log, spec_parse_drm(bad[i], &d));
		CHECK(log.ret == -EINVAL, "'%s' gives %d", bad[i], log.ret);
		CHECK(strstr(log.text, "drm backend: unknown option") && strstr(log.text, word),
		      "'%s' logs '%s'", bad[i], log.text);
		spec_finish_drm(&d);
	}
}

static void fbdev_defaults_to_fb0_dithered_with_panning(void)
{
	struct fbdev_spec f;

	CHECK(spec_parse_fbdev(NULL, &f) == 0, "parse");
	CHECK(same(f.device, FBDEV_DEFAULT_DEVICE), "device %s", f.device);
	CHECK(f.dither && !f.nopan, "dithered, panning");
	spec_finish_fbdev(&f);

	CHECK(spec_parse_fbdev("/dev/fb1,nopan,nodither", &f) == 0, "parse");
	CHECK(same(f.device, "/dev/fb1"), "device %s", f.device);
	CHECK(!f.dither && f.nopan, "undithered, no panning");
	spec_finish_fbdev(&f);
}

static void fbdev_refuses_bad_words_naming_them(void)
{
	const char *bad[] = {"fb1", ",/dev/fb1", "/dev/fb0,pan", "/dev/fb0:640x480"};
	const char *word[] = {"'fb1'", "'/dev/fb1'", "'pan'", "'640x480'"};

	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		struct fbdev_spec f;
		struct logged log;

		CAPTURE(log, spec_parse_fbdev(bad[i], &f));
		CHECK(log.ret == -EINVAL, "'%s' gives %d", bad[i], log.ret);
		CHECK(strstr(log.text, "fbdev backend: bad argument") && strstr(log.text, word[i]),
		      "'%s' logs '%s'", bad[i], log.text);
		spec_finish_fbdev(&f);
	}
}

static void gud_takes_ids_or_a_bus_address_and_options(void)
{
	struct gud_spec g;

	CHECK(spec_parse_gud(NULL, &g) == 0 && !g.vid && !g.pid && !g.bus && !g.addr && g.lz4 &&
		      !g.format && !g.width && !g.height,
	      "defaults");
	CHECK(spec_parse_gud("1d50:614D,nolz4,format=rgb565,320x240", &g) == 0 && g.vid == 0x1d50 &&
		      g.pid == 0x614d && !g.lz4 && g.format == GUD_FORMAT_RGB565 &&
		      g.width == 320 && g.height == 240,
	      "VID:PID and every option");
	CHECK(spec_parse_gud("3.12,format=r1", &g) == 0 && g.bus == 3 && g.addr == 12 && !g.vid &&
		      g.format == GUD_FORMAT_R1 && g.lz4,
	      "BUS.ADDR");
	CHECK(spec_parse_gud(",16384x1", &g) == 0 && g.width == 16384 && g.height == 1,
	      "a mode only");
}

static void gud_refuses_bad_words_naming_them(void)
{
	const char *bad[] = {"1d50",	     "1d50:614d:1", "0:614d",	 "12345:1", "1d50:xyz",
			     "0.1",	     "1.128",	    "256.1",	 "1.2.3",   "1d50:614d,lz4",
			     ",format=rgba", ",0x10",	    ",16385x10", ",10x10x", "1.2:1d50"};
	const char *word[] = {"1d50",	       "'1'",	  "'0'",	"'12345'",  "'xyz'",
			      "'0.1'",	       "'1.128'", "'256.1'",	"'1.2.3'",  "'lz4'",
			      "'format=rgba'", "'0x10'",  "'16385x10'", "'10x10x'", "'1d50'"};

	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		struct gud_spec g;
		struct logged log;

		CAPTURE(log, spec_parse_gud(bad[i], &g));
		CHECK(log.ret == -EINVAL, "'%s' gives %d", bad[i], log.ret);
		CHECK(strstr(log.text, "gud backend: ") && strstr(log.text, word[i]),
		      "'%s' logs '%s'", bad[i], log.text);
	}
}

int main(void)
{
	RUN(mem_defaults_are_an_800x480_xrgb8888_panel);
	RUN(mem_takes_size_format_file_and_dither);
	RUN(mem_refuses_bad_words_naming_them);
	RUN(drm_defaults_choose_card0_and_its_preferred_mode);
	RUN(drm_takes_device_connector_mode_and_options);
	RUN(drm_refuses_unknown_options_naming_them);
	RUN(fbdev_defaults_to_fb0_dithered_with_panning);
	RUN(fbdev_refuses_bad_words_naming_them);
	RUN(gud_takes_ids_or_a_bus_address_and_options);
	RUN(gud_refuses_bad_words_naming_them);
	return check_done();
}
