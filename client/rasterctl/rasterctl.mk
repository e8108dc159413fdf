# SPDX-License-Identifier: MIT
# rasterctl: the command-line tool and scene files. It is a user of
# librasterd like any other, linked with the static library and seeing only
# rasterd.h (and proto.h's limits in the scene parser). Only rasterctl links
# libpng (its PNG reader and writer), and the PNG reader's test and fuzz
# target, which also use zlib's crc32.
PNG_CFLAGS := $(shell $(PKG_CONFIG) --cflags libpng 2>/dev/null)
PNG_LIBS   := $(shell $(PKG_CONFIG) --libs libpng 2>/dev/null || echo -lpng)
ZLIB_LIBS  := $(shell $(PKG_CONFIG) --libs zlib 2>/dev/null || echo -lz)

# The part of rasterctl that tests and the fuzzer link: the scene parser.
RASTERCTL_LIB := $(B)/librasterctl.a
RASTERCTL_OBJ := $(B)/client/rasterctl/rasterctl.o $(B)/client/rasterctl/pngout.o \
		 $(B)/client/rasterctl/pngin.o $(B)/client/rasterctl/upload.o \
		 $(B)/client/rasterctl/watch.o

$(RASTERCTL_LIB): $(B)/client/rasterctl/scene.o $(B)/client/rasterctl/words.o \
		   $(B)/client/rasterctl/color.o
	$(AR) rcs $@ $^

$(B)/client/rasterctl/pngout.o $(B)/client/rasterctl/pngin.o: CPPFLAGS += $(PNG_CFLAGS)
$(B)/client/rasterctl/rasterctl.o: CPPFLAGS += -DRASTERCTL_VERSION='"$(VERSION)"'


# The rasterctl test writes PNGs for it to draw with libpng.
$(B)/tests/unit/test_client_rasterctl.o: CPPFLAGS += $(PNG_CFLAGS) -DMAKE_VERSION='"$(VERSION)"' 
$(B)/tests/test_client_rasterctl: TEST_LDLIBS = $(PNG_LIBS)

# The PNG reader's test writes its PNGs with libpng and links the reader.
$(B)/tests/unit/test_png.o: CPPFLAGS += $(PNG_CFLAGS)
$(B)/tests/test_png: $(B)/client/rasterctl/pngin.o
$(B)/tests/test_png: TEST_LDLIBS = $(PNG_LIBS) $(ZLIB_LIBS)

$(B)/rasterctl: $(RASTERCTL_OBJ) $(RASTERCTL_LIB) $(CLIENT_A)
	$(CC) $(LDFLAGS) -o $@ $^ $(PNG_LIBS) -lm

all: $(B)/rasterctl

# The completion's test drives client/rasterctl/rasterctl.bash through bash
# against the rasterctl built, through a wrapper that names both.
COMPLETION_TEST := $(B)/tests/test_rasterctl_completion
$(COMPLETION_TEST): tests/unit/test_rasterctl_completion.sh client/rasterctl/rasterctl.bash \
		| $(B)/rasterctl
	@mkdir -p $(dir $@)
	printf '#!/bin/sh\nexec bash %s %s %s\n' '$(abspath $<)' '$(abspath $(B)/rasterctl)' \
		'$(abspath client/rasterctl/rasterctl.bash)' >$@
	chmod +x $@
CHECK_PROGS += $(COMPLETION_TEST)
check: $(COMPLETION_TEST)

# The scene tests link the parser; the rasterctl test runs the tool.
TEST_LIBS += $(RASTERCTL_LIB)
$(B)/tests/test_client_rasterctl: | $(B)/rasterctl

# The bash completion (client/rasterctl/rasterctl.bash), loaded on demand by
# bash-completion from its completions directory under the command's name.
BASHCOMPDIR ?= $(PREFIX)/share/bash-completion/completions

install: install-rasterctl
.PHONY: install-rasterctl
install-rasterctl: $(B)/rasterctl
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(BASHCOMPDIR)
	install -m 0755 $(B)/rasterctl $(DESTDIR)$(BINDIR)/rasterctl
	install -m 0644 client/rasterctl/rasterctl.bash $(DESTDIR)$(BASHCOMPDIR)/rasterctl

# The text integration test drives the daemon through the library and runs rasterctl.
$(B)/tests/integration/test_daemon_librasterd_text.o: CPPFLAGS += \
	-DRASTERCTL_BIN='"$(abspath $(B)/rasterctl)"'
$(B)/tests/integration/test_daemon_librasterd_text: $(B)/librasterd.a | $(B)/rasterctl
