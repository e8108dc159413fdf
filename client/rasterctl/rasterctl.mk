# SPDX-License-Identifier: MIT
# rasterctl: the command-line tool and scene files. It is a user of
# librasterd like any other, linked with the static library and seeing only
# rasterd.h (and proto.h's limits in the scene parser). Only rasterctl links
# libpng.
PNG_CFLAGS := $(shell $(PKG_CONFIG) --cflags libpng 2>/dev/null)
PNG_LIBS   := $(shell $(PKG_CONFIG) --libs libpng 2>/dev/null || echo -lpng)

# The part of rasterctl that tests and the fuzzer link: the scene parser.
RASTERCTL_LIB := $(B)/librasterctl.a
RASTERCTL_OBJ := $(B)/client/rasterctl/rasterctl.o $(B)/client/rasterctl/pngout.o

$(RASTERCTL_LIB): $(B)/client/rasterctl/scene.o
	$(AR) rcs $@ $^

$(B)/client/rasterctl/pngout.o: CPPFLAGS += $(PNG_CFLAGS)

$(B)/rasterctl: $(RASTERCTL_OBJ) $(RASTERCTL_LIB) $(CLIENT_A)
	$(CC) $(LDFLAGS) -o $@ $^ $(PNG_LIBS)

all: $(B)/rasterctl

# The scene tests link the parser; the rasterctl test runs the tool.
TEST_LIBS += $(RASTERCTL_LIB)
$(B)/tests/test_client_rasterctl: | $(B)/rasterctl

install: install-rasterctl
.PHONY: install-rasterctl
install-rasterctl: $(B)/rasterctl
	install -d $(DESTDIR)$(BINDIR)
	install -m 0755 $(B)/rasterctl $(DESTDIR)$(BINDIR)/rasterctl
