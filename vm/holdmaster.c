// SPDX-License-Identifier: MIT
/*
 * Holds DRM master of a device (the first opener gets it) until its
 * standard input ends, so that the guest can start rasterd on a display
 * that is not yet its own. Prints "master" once it holds it.
 * usage: holdmaster /dev/dri/cardN
 */
#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>
#include <xf86drm.h>

int main(int argc, char **argv)
{
	int fd = open(argc > 1 ? argv[1] : "/dev/dri/card0", O_RDWR | O_CLOEXEC);
	char c;

	if (fd < 0 || !drmIsMaster(fd)) {
		fprintf(stderr, "holdmaster: not DRM master\n");
		return 1;
	}
	printf("master\n");
	fflush(stdout);
	while (read(0, &c, 1) == 1)
		;
	close(fd);
	return 0;
}
