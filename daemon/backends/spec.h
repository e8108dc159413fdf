/* SPDX-License-Identifier: MIT */
/*
 * What each backend's argument text asks for: the text after "name:" in
 * --backend, words separated by ':' (positional) or ',' (options: every
 * word after the first ','), empty words skipped. Pure: parsing needs no
 * device. Each parse fills in the defaults, then the words given; a bad
 * word is logged, naming it, and gives -EINVAL; out of memory -ENOMEM. The
 * strings are owned by the spec: free them with its finish function (also
 * after a failed parse).
 */
#ifndef BACKENDS_SPEC_H
#define BACKENDS_SPEC_H

#include <stdbool.h>
#include <stdint.h>

#define MEM_DEFAULT_WIDTH 800
#define MEM_DEFAULT_HEIGHT 480
#define MEM_DEFAULT_FILE "/run/rasterd/rasterd.mem"
#define DRM_DEFAULT_DEVICE "/dev/dri/card0"
#define FBDEV_DEFAULT_DEVICE "/dev/fb0"

/* mem: [WxH][:FORMAT][,file=PATH][,dither]; sides 1 to RASTER_MAX_DIM. */
struct mem_spec {
	uint32_t width, height;
	uint32_t format; /* enum proto_format */
	char *path;
	bool dither;
};

/* drm: [DEVICE][:CONNECTOR][:WxH[@HZ]][,rgb565|,xrgb8888][,nodither]. */
struct drm_spec {
	char *device, *connector;    /* connector NULL: the first connected one */
	uint32_t width, height, hz; /* width 0: the preferred mode; hz 0: any rate */
	uint32_t format;	     /* enum proto_format, 0 to choose */
	bool dither;
};

/* fbdev: [/dev/fbN][,nopan][,nodither]. */
struct fbdev_spec {
	char *device;
	bool dither, nopan;
};

/*
 * gud: [VID:PID|BUS.ADDR][,nolz4][,format=NAME][,WxH]. VID and PID in hex
 * (1 to 4 digits), BUS and ADDR in decimal (1 to 255, 1 to 127); none of
 * them: the first GUD interface of 1d50:614d or 16d0:10a9. Sides 1 to
 * RASTER_MAX_DIM.
 */
struct gud_spec {
	uint16_t vid, pid;	/* 0: the known GUD ids */
	uint8_t bus, addr;	/* 0: any */
	bool lz4;		/* false with nolz4 */
	uint8_t format;		/* enum gud_format, 0 to choose */
	uint32_t width, height; /* 0: the preferred mode */
};

int spec_parse_mem(const char *args, struct mem_spec *out);
void spec_finish_mem(struct mem_spec *s);
int spec_parse_drm(const char *args, struct drm_spec *out);
void spec_finish_drm(struct drm_spec *s);
int spec_parse_fbdev(const char *args, struct fbdev_spec *out);
void spec_finish_fbdev(struct fbdev_spec *s);
int spec_parse_gud(const char *args, struct gud_spec *out);

#endif
