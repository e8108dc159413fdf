// SPDX-License-Identifier: MIT
/*
 * A pattern writer that proves the VM harness without rasterd: it fills
 * the visible page of an fbdev device with pixel (x, y) =
 * RGB((7x) & 255, (5y) & 255, (3(x+y)) & 255), packed by the var
 * screeninfo bitfields, so the host can check its screendump.
 * usage: probe /dev/fbN
 */
#include <fcntl.h>
#include <linux/fb.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

static uint32_t pack(const struct fb_var_screeninfo *v, uint32_t r, uint32_t g, uint32_t b)
{
	return (r >> (8 - v->red.length)) << v->red.offset |
	       (g >> (8 - v->green.length)) << v->green.offset |
	       (b >> (8 - v->blue.length)) << v->blue.offset;
}

static void fill(uint8_t *page, const struct fb_var_screeninfo *v, uint32_t line)
{
	uint32_t bytes = v->bits_per_pixel / 8;

	for (uint32_t y = 0; y < v->yres; y++) {
		for (uint32_t x = 0; x < v->xres; x++) {
			uint32_t p = pack(v, (7 * x) & 255, (5 * y) & 255, (3 * (x + y)) & 255);

			memcpy(page + y * line + x * bytes, &p, bytes);
		}
	}
}

int main(int argc, char **argv)
{
	struct fb_var_screeninfo var;
	struct fb_fix_screeninfo fix;
	int fd = open(argc > 1 ? argv[1] : "/dev/fb0", O_RDWR);

	if (fd < 0 || ioctl(fd, FBIOGET_VSCREENINFO, &var) ||
	    ioctl(fd, FBIOGET_FSCREENINFO, &fix)) {
		perror("probe");
		return 1;
	}
	printf("probe: %ux%u virtual %ux%u bpp %u line %u r%u/%u g%u/%u b%u/%u smem %u\n", var.xres,
	       var.yres, var.xres_virtual, var.yres_virtual, var.bits_per_pixel, fix.line_length,
	       var.red.offset, var.red.length, var.green.offset, var.green.length, var.blue.offset,
	       var.blue.length, fix.smem_len);
	if (var.bits_per_pixel < 16 || var.bits_per_pixel % 8) {
		fprintf(stderr, "probe: %u bpp not supported\n", var.bits_per_pixel);
		return 1;
	}
	uint8_t *fb = mmap(NULL, fix.smem_len, PROT_WRITE, MAP_SHARED, fd, 0);

	if (fb == MAP_FAILED) {
		perror("probe: mmap");
		return 1;
	}
	fill(fb + (size_t)var.yoffset * fix.line_length, &var, fix.line_length);
	munmap(fb, fix.smem_len);
	close(fd);
	return 0;
}
