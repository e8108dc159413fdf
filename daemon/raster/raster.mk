# SPDX-License-Identifier: MIT
# The rasterizer: a static library of pure functions, libc and libm only.
RASTER_SRC := $(wildcard daemon/raster/*.c)
RASTER_LIB := $(B)/libraster.a

$(RASTER_LIB): $(RASTER_SRC:%.c=$(B)/%.o)
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^

all: $(RASTER_LIB)
