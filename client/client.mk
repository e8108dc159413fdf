# SPDX-License-Identifier: MIT
# librasterd (shared and static, only rd_* exported) and its pkg-config file
# (written by install). The library's objects, proto included, are built
# position-independent with hidden visibility in $(B)/pic; rasterd.h marks
# the exported calls. rasterctl, a user of the library's public API, has its
# own fragment in client/rasterctl/.
BINDIR     ?= $(PREFIX)/bin
LIBDIR     ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include

CLIENT_VERSION := $(VERSION)
CLIENT_SONAME  := librasterd.so.1
CLIENT_LIB_SRC := client/conn.c client/draw.c client/events.c client/snapshot.c \
		  client/tessellate.c client/texture.c client/buffers.c client/panel.c \
		  client/text.c client/server_info.c \
		  $(PROTO_SRC)
CLIENT_PIC_OBJ := $(CLIENT_LIB_SRC:%.c=$(B)/pic/%.o)
CLIENT_SO      := $(B)/librasterd.so
CLIENT_A       := $(B)/librasterd.a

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
	$(OBJCOPY) --localize-hidden $(B)/pic/librasterd.o
	rm -f $@
	$(AR) rcs $@ $(B)/pic/librasterd.o

all: $(CLIENT_SO) $(CLIENT_A)

# Client tests link the static library; the export test reads the shared one.
TEST_LIBS += $(CLIENT_A)
$(B)/tests/test_client_exports: | $(CLIENT_SO)

install: install-client
.PHONY: install-client
# rasterd.pc is written at install time, so that it names the PREFIX given then.
install-client: $(CLIENT_SO) $(CLIENT_A)
	install -d $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(INCLUDEDIR)
	install -m 0755 $(B)/$(CLIENT_SONAME) $(DESTDIR)$(LIBDIR)/$(CLIENT_SONAME)
	ln -sf $(CLIENT_SONAME) $(DESTDIR)$(LIBDIR)/librasterd.so
	install -m 0644 $(CLIENT_A) $(DESTDIR)$(LIBDIR)/librasterd.a
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' \
	    -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|' -e 's|@VERSION@|$(CLIENT_VERSION)|' \
	    client/rasterd.pc.in > $(DESTDIR)$(LIBDIR)/pkgconfig/rasterd.pc
	chmod 0644 $(DESTDIR)$(LIBDIR)/pkgconfig/rasterd.pc
	install -m 0644 client/rasterd.h $(DESTDIR)$(INCLUDEDIR)/rasterd.h

include client/rasterctl/rasterctl.mk
