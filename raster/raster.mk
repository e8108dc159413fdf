# SPDX-License-Identifier: MIT
# The rasterizer: a static library of pure functions, libc and libm only.
# Its public face is raster/include/ (raster.h, rect.h, turns.h), the only raster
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

# Files outside raster/ that test its internals: only these see the private
# headers, through RASTER_PRIVATE.
RASTER_PRIVATE_USERS := tests/unit/test_fill.c tests/unit/test_fill_band.c tests/unit/test_bigint.c tests/unit/test_line_cut.c \
	tests/unit/test_blend.c tests/unit/test_sampler.c tests/unit/test_target.c tests/unit/test_path.c
$(RASTER_PRIVATE_USERS:%.c=$(B)/%.o): CPPFLAGS += $(RASTER_PRIVATE)

# Part of make check: no other file outside raster/ includes a private
# header, whether by its name (a header beside raster's sources) or by a
# path into raster/ other than raster/include/. An include found beside the
# including file is resolved there first, as the compiler does.
.PHONY: check-raster-private
check: check-raster-private
check-raster-private:
	@bad=$$(grep -rHE --include='*.[ch]' --exclude-dir=raster --exclude-dir=.git \
		--exclude-dir='build*' --exclude-dir='$(B)' '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' . | \
	sed -E 's|^\./||; s|^([^:]*):[^"]*"([^"]*)".*|\1 \2|' | \
	while read -r f h; do \
		case " $(RASTER_PRIVATE_USERS) " in *" $$f "*) continue ;; esac; \
		p=$$h; \
		if [ -e "$$(dirname "$$f")/$$h" ]; then \
			p=$$(realpath -m --relative-to=. "$$(dirname "$$f")/$$h"); \
		elif [ -e "raster/$$h" ]; then \
			p=raster/$$h; \
		fi; \
		case $$p in raster/include/*) ;; raster/*) echo "$$f: includes raster's private \"$$h\"" ;; esac; \
	done); \
	if [ -n "$$bad" ]; then echo "$$bad" >&2; exit 1; fi
