// SPDX-License-Identifier: MIT
/*
 * Fuzz target: rasterctl's PNG reader (client/rasterctl/pngin.c). The input
 * is a PNG file; it is read twice, as it is and with every chunk's CRC set
 * right, so that mutations get past libpng's CRC check into the chunks'
 * contents, the inflated rows and the transformations. A read must give an
 * image of a size allowed, with no reason given, or an error with a reason
 * and no image; ASan sees what the reader writes out of bounds, and the
 * leak checker what an error path forgets.
 *
 * Inputs whose header claims more than 2^20 pixels are skipped: a short
 * file claiming 16384 x 16384 makes the reader allocate 1 GiB before it
 * meets the end, which would cost the fuzzer its speed and find nothing.
 * test_png reads such headers.
 */
#include <errno.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "../tests/png_crc.h"
#include "fuzz.h"
#include "rasterctl/pngin.h"

static void read_and_check(const uint8_t *data, size_t size)
{
	struct pngin_image img;
	char why[PNGIN_WHY_MAX];
	int ret;

	memset(why, 0, sizeof(why));
	ret = pngin_read_mem(data, size, &img, why);
	if (ret != 0) {
		FUZZ_ASSERT(!img.px && why[0] && memchr(why, '\0', sizeof(why)));
		FUZZ_ASSERT(ret == -EINVAL || ret == -E2BIG || ret == -ENOMEM);
		return;
	}
	FUZZ_ASSERT(img.px && img.w >= 1 && img.h >= 1);
	FUZZ_ASSERT(img.w <= PNGIN_MAX_SIDE && img.h <= PNGIN_MAX_SIDE);
	FUZZ_ASSERT(!why[0]);
	free(img.px);
}

/* Whether the IHDR (first, after the signature) claims at most 2^20 pixels. */
static bool small_claim(const uint8_t *data)
{
	return (uint64_t)chunk_be32(data + 16) * chunk_be32(data + 20) <= 1u << 20;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	uint8_t *fixed;

	if (size >= 24 && !small_claim(data))
		return 0;
	read_and_check(data, size);
	fixed = malloc(size ? size : 1);
	if (!fixed)
		return 0;
	memcpy(fixed, data, size);
	chunks_fix_crc(fixed, size);
	read_and_check(fixed, size);
	free(fixed);
	return 0;
}
