/* SPDX-License-Identifier: MIT */
/* A sysfs backlight's brightness and bl_power files (sysfs_backlight.h). */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "log.h"
#include "sysfs_backlight.h"

#define FB_BLANK_UNBLANK_VALUE 0
#define FB_BLANK_POWERDOWN_VALUE 4

/* A decimal number from the start of fd's text: 0 or -errno. */
static int read_number(int fd, uint32_t *out)
{
	char buf[32], *end;
	ssize_t n = pread(fd, buf, sizeof(buf) - 1, 0);
	unsigned long v;

	if (n < 0)
		return -errno;
	buf[n] = '\0';
	errno = 0;
	v = strtoul(buf, &end, 10);
	if (end == buf || (*end && *end != '\n') || errno || v > UINT32_MAX)
		return -EINVAL;
	*out = (uint32_t)v;
	return 0;
}

/* Write v as sysfs wants it, "v\n" (a regular file is cut after it). */
static int write_number(int fd, uint32_t v)
{
	char buf[16];
	int len = snprintf(buf, sizeof(buf), "%u\n", v);

	errno = 0;
	if (pwrite(fd, buf, (size_t)len, 0) != len)
		return errno ? -errno : -EIO;
	/* sysfs attributes have no length to cut: only the test's plain files need it */
	(void)!ftruncate(fd, len);
	return 0;
}

static int open_in(int dir, const char *name, int flags)
{
	return openat(dir, name, flags | O_CLOEXEC);
}

static int open_files(struct sysfs_backlight *bl, int dir)
{
	int max_fd = open_in(dir, "max_brightness", O_RDONLY), ret;

	if (max_fd < 0) {
		ret = -errno;
		log_error("backlight: %s/max_brightness: %s", bl->path, strerror(errno));
		return ret;
	}
	ret = read_number(max_fd, &bl->max);
	close(max_fd);
	if (ret == 0 && bl->max == 0)
		ret = -EINVAL;
	if (ret < 0) {
		log_error("backlight: %s/max_brightness: not a number above 0", bl->path);
		return ret;
	}
	bl->brightness_fd = open_in(dir, "brightness", O_RDWR);
	if (bl->brightness_fd < 0) {
		ret = -errno;
		log_error("backlight: %s/brightness: %s", bl->path, strerror(errno));
		return ret;
	}
	bl->power_fd = open_in(dir, "bl_power", O_RDWR);
	if (bl->power_fd < 0 && errno != ENOENT) {
		ret = -errno;
		log_error("backlight: %s/bl_power: %s", bl->path, strerror(errno));
		return ret;
	}
	return 0;
}

int sysfs_backlight_open(struct sysfs_backlight *bl, const char *name_or_path)
{
	int dir, ret;

	bl->brightness_fd = bl->power_fd = -1;
	if (strchr(name_or_path, '/'))
		ret = snprintf(bl->path, sizeof(bl->path), "%s", name_or_path);
	else
		ret = snprintf(bl->path, sizeof(bl->path), SYSFS_BACKLIGHT_CLASS "/%s",
			       name_or_path);
	if (ret < 0 || (size_t)ret >= sizeof(bl->path) || !*name_or_path) {
		log_error("backlight: '%s': not a name or a path of one", name_or_path);
		return -EINVAL;
	}
	dir = open(bl->path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
	if (dir < 0) {
		ret = -errno;
		log_error("backlight: %s: %s", bl->path, strerror(errno));
		return ret;
	}
	ret = open_files(bl, dir);
	close(dir);
	return ret;
}

void sysfs_backlight_close(struct sysfs_backlight *bl)
{
	if (bl->brightness_fd >= 0)
		close(bl->brightness_fd);
	if (bl->power_fd >= 0)
		close(bl->power_fd);
	bl->brightness_fd = bl->power_fd = -1;
}

int sysfs_backlight_get(const struct sysfs_backlight *bl, uint32_t *value)
{
	return read_number(bl->brightness_fd, value);
}

int sysfs_backlight_set(const struct sysfs_backlight *bl, uint32_t value)
{
	int ret = write_number(bl->brightness_fd, value < bl->max ? value : bl->max);

	if (ret < 0)
		log_error("backlight: %s/brightness: %s", bl->path, strerror(-ret));
	return ret;
}

int sysfs_backlight_power(const struct sysfs_backlight *bl, bool on)
{
	int ret;

	if (bl->power_fd < 0)
		return -ENOENT;
	ret = write_number(bl->power_fd, on ? FB_BLANK_UNBLANK_VALUE : FB_BLANK_POWERDOWN_VALUE);
	if (ret < 0)
		log_error("backlight: %s/bl_power: %s", bl->path, strerror(-ret));
	return ret;
}

uint32_t sysfs_backlight_from_percent(uint32_t max, unsigned percent)
{
	uint64_t v = ((uint64_t)percent * max + 50) / 100;

	if (percent > 100)
		v = max;
	return v < 1 ? 1 : (uint32_t)v;
}

unsigned sysfs_backlight_to_percent(uint32_t max, uint32_t value)
{
	if (value >= max)
		return 100;
	return (unsigned)(((uint64_t)value * 100 + max / 2) / max);
}
