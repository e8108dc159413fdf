// SPDX-License-Identifier: MIT
/*
 * Replays a fuzz target's seed corpus and regression inputs through its
 * LLVMFuzzerTestOneInput without libFuzzer, so make check (and make
 * check-sanitize) keep every crash ever found fixed. FUZZ_DIRS names the
 * directories, separated by ':'. One "ok" line per regression input and
 * one per corpus; a crash ends the program, which tests/run counts.
 */
#include <dirent.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"

static int replay_file(const char *path)
{
	FILE *f = fopen(path, "rb");
	uint8_t *buf;
	long len;

	if (!f)
		return -1;
	if (fseek(f, 0, SEEK_END) < 0 || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) < 0) {
		fclose(f);
		return -1;
	}
	buf = malloc(len ? (size_t)len : 1);
	if (!buf || fread(buf, 1, (size_t)len, f) != (size_t)len) {
		free(buf);
		fclose(f);
		return -1;
	}
	fclose(f);
	LLVMFuzzerTestOneInput(buf, (size_t)len);
	free(buf);
	return 0;
}

/* Every regular file of dir; per_file: an ok line for each. Missing dir: 0 inputs. */
static void replay_dir(const char *dir, bool per_file)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	char path[4096];
	int n = 0, bad = 0;

	while (d && (e = readdir(d))) {
		if (e->d_name[0] == '.')
			continue;
		snprintf(path, sizeof(path), "%s/%s", dir, e->d_name);
		if (replay_file(path) < 0) {
			printf("#   cannot read %s\n", path);
			bad++;
		} else if (per_file) {
			printf("ok - %s replays cleanly\n", path);
		}
		n++;
	}
	if (d)
		closedir(d);
	if (!per_file || bad)
		printf("%s - %s: %d inputs replay cleanly\n", bad ? "not ok" : "ok", dir, n - bad);
}

int main(void)
{
	char dirs[] = FUZZ_DIRS;

	for (char *save = NULL, *dir = strtok_r(dirs, ":", &save); dir;
	     dir = strtok_r(NULL, ":", &save))
		replay_dir(dir, strstr(dir, "/regressions/") != NULL);
	return 0;
}
