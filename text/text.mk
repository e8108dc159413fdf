# SPDX-License-Identifier: MIT
# The text engine (libtext.a): FreeType, HarfBuzz and fontconfig, built when
# pkg-config finds all three (HAVE_TEXT := 1). Its public face is
# text/include/text.h, on every compile's include path; the private
# engine.h beside the sources is text's own. Its tests link libtext, the
# rasterizer and TEXT_LIBS. Without the libraries the rest still builds and
# those tests are left out (UNIT_SKIP, tests/tests.mk).
CPPFLAGS += -Itext/include
TEXT_TESTS := $(addprefix tests/unit/,test_text_shape.c test_glyph_coverage.c \
	test_text_cache.c test_text_layout.c)

ifeq ($(call have,freetype2)$(call have,harfbuzz)$(call have,fontconfig),111)
HAVE_TEXT   := 1
TEXT_CFLAGS := $(shell $(PKG_CONFIG) --cflags freetype2 harfbuzz fontconfig)
TEXT_LIBS   := $(shell $(PKG_CONFIG) --libs freetype2 harfbuzz fontconfig)
TEXT_SRC    := $(wildcard text/*.c)
TEXT_LIB    := $(B)/libtext.a

$(B)/text/%.o: CPPFLAGS += $(TEXT_CFLAGS)
$(TEXT_LIB): $(TEXT_SRC:%.c=$(B)/%.o)
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^

all: $(TEXT_LIB)

TEXT_TEST_BIN := $(TEXT_TESTS:tests/unit/%.c=$(B)/tests/%)
$(TEXT_TESTS:%.c=$(B)/%.o): CPPFLAGS += $(TEXT_CFLAGS)
$(TEXT_TEST_BIN): $(TEXT_LIB)
$(TEXT_TEST_BIN): TEST_LDLIBS += $(TEXT_LIB) $(RASTER_LIB) $(TEXT_LIBS)
else
$(info rasterd: freetype2, harfbuzz or fontconfig not found (install libfreetype-dev libharfbuzz-dev libfontconfig-dev); text is not built)
UNIT_SKIP += $(TEXT_TESTS)
endif
