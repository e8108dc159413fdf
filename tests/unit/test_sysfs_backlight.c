/* SPDX-License-Identifier: MIT */
/*
 * A sysfs backlight (daemon/sysfs_backlight.h) in a temporary directory
 * standing for /sys/class/backlight/NAME: what is read and written, and
 * how; bl_power; files missing or holding no number; and the percent
 * scale against a double-precision reference at every percent and a
 * range of max_brightness, the round trip included.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../check.h"
#include "sysfs_backlight.h"

static char dir[64];

static void put(const char *name, const char *text)
{
	char file[128];
	FILE *f;

	snprintf(file, sizeof(file), "%s/%s", dir, name);
	f = fopen(file, "w");
	if (f) {
		fputs(text, f);
		fclose(f);
	}
}

/* The whole text of a file (NUL-ended in buf). */
static const char *text(const char *name, char *buf, size_t cap)
{
	char file[128];
	FILE *f;
	size_t n = 0;

	snprintf(file, sizeof(file), "%s/%s", dir, name);
	f = fopen(file, "r");
	if (f) {
		n = fread(buf, 1, cap - 1, f);
		fclose(f);
	}
	buf[n] = '\0';
	return buf;
}

static void make_dir(const char *max, const char *brightness, bool bl_power)
{
	static const char *const names[] = {"max_brightness", "brightness", "bl_power"};
	char file[128];

	if (!dir[0]) {
		snprintf(dir, sizeof(dir), "/tmp/rasterd-sysfs-XXXXXX");
		if (!mkdtemp(dir))
			dir[0] = '\0';
	}
	for (size_t i = 0; i < 3; i++) {
		snprintf(file, sizeof(file), "%s/%s", dir, names[i]);
		unlink(file);
	}
	if (max)
		put("max_brightness", max);
	if (brightness)
		put("brightness", brightness);
	if (bl_power)
		put("bl_power", "0\n");
}

static void reads_and_writes_as_sysfs_does(void)
{
	struct sysfs_backlight bl;
	uint32_t v = 0;
	char buf[64];

	make_dir("1023\n", "1000\n", true);
	CHECK(sysfs_backlight_open(&bl, dir) == 0, "open %s", dir);
	CHECK(bl.max == 1023 && bl.power_fd >= 0, "max %u, bl_power fd %d", bl.max, bl.power_fd);
	CHECK(sysfs_backlight_get(&bl, &v) == 0 && v == 1000, "brightness %u", v);
	/* a shorter number replaces the longer one whole */
	CHECK(sysfs_backlight_set(&bl, 5) == 0, "set 5");
	CHECK(strcmp(text("brightness", buf, sizeof(buf)), "5\n") == 0, "brightness file '%s'",
	      buf);
	CHECK(sysfs_backlight_get(&bl, &v) == 0 && v == 5, "read back %u", v);
	/* over max is written as max */
	CHECK(sysfs_backlight_set(&bl, 5000) == 0, "set 5000");
	CHECK(strcmp(text("brightness", buf, sizeof(buf)), "1023\n") == 0, "over max wrote '%s'",
	      buf);
	CHECK(sysfs_backlight_power(&bl, false) == 0, "power off");
	CHECK(strcmp(text("bl_power", buf, sizeof(buf)), "4\n") == 0, "bl_power off '%s'", buf);
	CHECK(sysfs_backlight_power(&bl, true) == 0, "power on");
	CHECK(strcmp(text("bl_power", buf, sizeof(buf)), "0\n") == 0, "bl_power on '%s'", buf);
	sysfs_backlight_close(&bl);
	CHECK(bl.brightness_fd == -1 && bl.power_fd == -1, "closed");
}

static void without_bl_power_power_is_enoent(void)
{
	struct sysfs_backlight bl;

	make_dir("255", "0", false);
	CHECK(sysfs_backlight_open(&bl, dir) == 0, "open without bl_power");
	CHECK(bl.power_fd == -1, "bl_power fd %d", bl.power_fd);
	CHECK(sysfs_backlight_power(&bl, false) == -ENOENT, "power without bl_power");
	sysfs_backlight_close(&bl);
}

static void broken_devices_are_refused(void)
{
	static const struct {
		const char *max, *brightness;
	} cases[] = {
		{NULL, "10\n"}, {"255\n", NULL}, {"0\n", "0\n"},   {"abc\n", "1\n"},
		{"\n", "1\n"},	{"-5\n", "1\n"}, {"12x\n", "1\n"}, {"4294967296\n", "1\n"},
	};
	struct sysfs_backlight bl;

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		make_dir(cases[i].max, cases[i].brightness, true);
		CHECK(sysfs_backlight_open(&bl, dir) < 0, "case %zu (max '%s') opened", i,
		      cases[i].max ? cases[i].max : "none");
		sysfs_backlight_close(&bl);
	}
	CHECK(sysfs_backlight_open(&bl, "no-such-backlight-here") == -ENOENT, "missing name");
	CHECK(strcmp(bl.path, SYSFS_BACKLIGHT_CLASS "/no-such-backlight-here") == 0,
	      "a name is looked for under the class: %s", bl.path);
	sysfs_backlight_close(&bl);
	CHECK(sysfs_backlight_open(&bl, "") == -EINVAL, "empty name");
	sysfs_backlight_close(&bl);
	make_dir("255\n", "garbage\n", false);
	CHECK(sysfs_backlight_open(&bl, dir) == 0, "open with a garbage brightness");
	{
		uint32_t v = 77;

		CHECK(sysfs_backlight_get(&bl, &v) == -EINVAL && v == 77, "garbage read as %u", v);
	}
	sysfs_backlight_close(&bl);
}

static void percent_scale_matches_the_reference(void)
{
	static const uint32_t maxes[] = {1,   2,   3,	 7,    10,    99,     100,
					 101, 255, 1023, 4095, 65535, 120000, 4294967295u};
	int bad = 0;

	for (size_t m = 0; m < sizeof(maxes) / sizeof(maxes[0]); m++) {
		uint32_t max = maxes[m];

		for (unsigned p = 0; p <= 100; p++) {
			double want = floor((double)p * max / 100.0 + 0.5);
			uint32_t v = sysfs_backlight_from_percent(max, p);
			unsigned back = sysfs_backlight_to_percent(max, v);

			if (want < 1)
				want = 1;
			if ((double)v != want && bad++ < 5)
				CHECK(0, "max %u, %u%%: %u, want %.0f", max, p, v, want);
			/* at 100 steps or more, each percent comes back */
			if (max >= 100 && p >= 1 && back != p && bad++ < 5)
				CHECK(0, "max %u: %u%% -> %u -> %u%%", max, p, v, back);
			if (fabs((double)back - floor((double)v * 100.0 / max + 0.5)) > 0 &&
			    bad++ < 5)
				CHECK(0, "max %u: %u back to %u%%", max, v, back);
		}
	}
	CHECK(bad == 0, "%d mismatches", bad);
	CHECK(sysfs_backlight_from_percent(1, 0) == 1 && sysfs_backlight_from_percent(1, 100) == 1,
	      "an on/off backlight is on at every percent");
	CHECK(sysfs_backlight_from_percent(255, 0) == 1, "0%% is the dimmest, not off");
	CHECK(sysfs_backlight_to_percent(255, 1000) == 100, "over max reads 100%%");
}

int main(void)
{
	RUN(reads_and_writes_as_sysfs_does);
	RUN(without_bl_power_power_is_enoent);
	RUN(broken_devices_are_refused);
	RUN(percent_scale_matches_the_reference);
	make_dir(NULL, NULL, false);
	rmdir(dir);
	return check_done();
}
