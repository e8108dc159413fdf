/* SPDX-License-Identifier: MIT */
/*
 * The one entry point every fuzz target defines. Built with libFuzzer
 * (make fuzz) or with fuzz/replay.c's main, which feeds it the seed corpus
 * and the regression inputs in make check. A target reports a broken
 * property by aborting, so both builds see it as a crash.
 */
#ifndef FUZZ_H
#define FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define FUZZ_ASSERT(cond)                                                                          \
	do {                                                                                       \
		if (!(cond)) {                                                                     \
			fprintf(stderr, "%s:%d: property broken: %s\n", __FILE__, __LINE__,        \
				#cond);                                                            \
			abort();                                                                   \
		}                                                                                  \
	} while (0)

#endif
