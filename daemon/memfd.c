// SPDX-License-Identifier: MIT
/* A client's memfd checked before it is mapped (memfd.h). */
#include <errno.h>
#include <fcntl.h>
#include <linux/magic.h>
#include <sys/stat.h>
#include <sys/vfs.h>

#include "memfd.h"

int memfd_check(int fd, uint64_t end, int *seals, const char **why)
{
	struct statfs fs;
	struct stat st;

	*seals = fcntl(fd, F_GET_SEALS);
	if (*seals < 0 || fstat(fd, &st) < 0 || !S_ISREG(st.st_mode) || fstatfs(fd, &fs) < 0 ||
	    fs.f_type != TMPFS_MAGIC) {
		*why = "the descriptor is not a memfd";
		return -EINVAL;
	}
	if (!(*seals & F_SEAL_SHRINK)) {
		*why = "the memfd is not sealed against shrinking (F_SEAL_SHRINK)";
		return -EINVAL;
	}
	/* read after the seal: the size can only grow from here */
	if (fstat(fd, &st) < 0 || (uint64_t)st.st_size < end)
		return -ERANGE;
	return 0;
}
