/* SPDX-License-Identifier: MIT */
/*
 * A sysfs backlight (/sys/class/backlight/NAME, where most boards put a
 * PWM backlight, or any directory holding the same files): brightness,
 * max_brightness and, when present, bl_power. The files are opened once,
 * when the daemon starts (before it drops privileges), and kept open.
 *
 * Percent to the device's scale: round(percent * max / 100), at least 1,
 * since 0 is the dimmest the backlight goes and not off (BLANK turns it
 * off); a backlight whose max_brightness is 1 is on or off, so every
 * percent is 1 there. Back: round(value * 100 / max). Owned by the panel.
 */
#ifndef SYSFS_BACKLIGHT_H
#define SYSFS_BACKLIGHT_H

#include <stdbool.h>
#include <stdint.h>

#define SYSFS_BACKLIGHT_CLASS "/sys/class/backlight"

struct sysfs_backlight {
	int brightness_fd; /* read and written */
	int power_fd;	   /* bl_power, or -1 when the device has none */
	uint32_t max;	   /* max_brightness, at least 1 */
	char path[256];	   /* the directory, for messages */
};

/*
 * Open NAME (a name under SYSFS_BACKLIGHT_CLASS: no '/') or a directory
 * path: 0, or -errno with the reason logged (naming the file).
 */
int sysfs_backlight_open(struct sysfs_backlight *bl, const char *name_or_path);
void sysfs_backlight_close(struct sysfs_backlight *bl); /* also after a failed open */

/* brightness now, in the device's scale: 0 or -errno. */
int sysfs_backlight_get(const struct sysfs_backlight *bl, uint32_t *value);
/* Write brightness (at most max): 0 or -errno (logged). */
int sysfs_backlight_set(const struct sysfs_backlight *bl, uint32_t value);
/*
 * bl_power: 0 (FB_BLANK_UNBLANK) when on, 4 (FB_BLANK_POWERDOWN) when
 * off; -ENOENT when there is no bl_power, else 0 or -errno (logged).
 */
int sysfs_backlight_power(const struct sysfs_backlight *bl, bool on);

uint32_t sysfs_backlight_from_percent(uint32_t max, unsigned percent);
unsigned sysfs_backlight_to_percent(uint32_t max, uint32_t value);

#endif
