# SPDX-License-Identifier: MIT
# The rasterizer: a static library of pure functions, libc and libm only.
# Its public face is raster/include/ (raster.h, rect.h), the only raster
# folder on every compile's include path; the private headers beside the
# sources are found by raster's own files alone. A unit test of an internal
# opts in with RASTER_PRIVATE.
RASTER_SRC := $(wildcard raster/*.c)
RASTER_LIB := $(B)/libraster.a
RASTER_PRIVATE := -Iraster

$(RASTER_LIB): $(RASTER_SRC:%.c=$(B)/%.o)
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^

all: $(RASTER_LIB)

# The internals a unit test reaches into.
$(B)/tests/unit/test_fill.o: CPPFLAGS += $(RASTER_PRIVATE)
