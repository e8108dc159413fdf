# SPDX-License-Identifier: MIT
# librasterd (shared and static, only rd_* exported), its pkg-config file
# (written by install), and rasterctl. The library's objects, proto included, are built
# position-independent with hidden visibility in $(B)/pic; rasterd.h marks
# the exported calls. Only rasterctl links libpng.
BINDIR     ?= $(PREFIX)/bin
LIBDIR     ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include

CLIENT_VERSION := $(VERSION)
CLIENT_SONAME  := librasterd.so.1
CLIENT_LIB_SRC := client/conn.c client/draw.c client/events.c client/snapshot.c $(PROTO_SRC)
CLIENT_PIC_OBJ := $(CLIENT_LIB_SRC:%.c=$(B)/pic/%.o)
CLIENT_SO      := $(B)/librasterd.so
CLIENT_A       := $(B)/librasterd.a

PNG_CFLAGS := $(shell $(PKG_CONFIG) --cflags libpng 2>/dev/null)
PNG_LIBS   := $(shell $(PKG_CONFIG) --libs libpng 2>/dev/null || echo -lpng)

# The parts of rasterctl that tests link: the scene parser.
RASTERCTL_LIB := $(B)/librasterctl.a
RASTERCTL_OBJ := $(B)/client/rasterctl.o $(B)/client/pngout.o

$(B)/pic/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) -fPIC -fvisibility=hidden -c -o $@ $<

$(B)/$(CLIENT_SONAME): $(CLIENT_PIC_OBJ)
	$(CC) $(LDFLAGS) -shared -Wl,-soname,$(CLIENT_SONAME) -o $@ $^

$(CLIENT_SO): $(B)/$(CLIENT_SONAME)
	ln -sf $(CLIENT_SONAME) $@

# The static library is one relocatable object whose hidden symbols are made
# local, so that it too exports only rd_* (proto_* and the internals would
# otherwise clash with an application's own names).
$(CLIENT_A): $(CLIENT_PIC_OBJ)
	$(CC) -r -nostdlib -o $(B)/pic/librasterd.o $^
	objcopy --localize-hidden $(B)/pic/librasterd.o
	rm -f $@
	$(AR) rcs $@ $(B)/pic/librasterd.o

$(RASTERCTL_LIB): $(B)/client/scene.o
	$(AR) rcs $@ $^

$(B)/client/pngout.o: CPPFLAGS += $(PNG_CFLAGS)

$(B)/rasterctl: $(RASTERCTL_OBJ) $(RASTERCTL_LIB) $(CLIENT_A)
	$(CC) $(LDFLAGS) -o $@ $^ $(PNG_LIBS)

all: $(CLIENT_SO) $(CLIENT_A) $(B)/rasterctl

# Client tests link the static library; the export test reads the shared
# one, the rasterctl test runs the tool.
TEST_LIBS += $(CLIENT_A) $(RASTERCTL_LIB)
$(B)/tests/test_client_exports: | $(CLIENT_SO)
$(B)/tests/test_client_rasterctl: | $(B)/rasterctl

install: install-client
.PHONY: install-client
# rasterd.pc is written at install time, so that it names the PREFIX given then.
install-client: $(CLIENT_SO) $(CLIENT_A) $(B)/rasterctl
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(INCLUDEDIR)
	install -m 0755 $(B)/rasterctl $(DESTDIR)$(BINDIR)/rasterctl
	install -m 0755 $(B)/$(CLIENT_SONAME) $(DESTDIR)$(LIBDIR)/$(CLIENT_SONAME)
	ln -sf $(CLIENT_SONAME) $(DESTDIR)$(LIBDIR)/librasterd.so
	install -m 0644 $(CLIENT_A) $(DESTDIR)$(LIBDIR)/librasterd.a
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' \
	    -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|' -e 's|@VERSION@|$(CLIENT_VERSION)|' \
	    client/rasterd.pc.in > $(DESTDIR)$(LIBDIR)/pkgconfig/rasterd.pc
	chmod 0644 $(DESTDIR)$(LIBDIR)/pkgconfig/rasterd.pc
	install -m 0644 client/rasterd.h $(DESTDIR)$(INCLUDEDIR)/rasterd.h
