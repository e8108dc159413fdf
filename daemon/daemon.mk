# SPDX-License-Identifier: MIT
# The daemon, $(B)/rasterd: event loop, connections, layers, compositor and
# output backends. drm is built when pkg-config finds libdrm, fbdev when the
# kernel headers are present; libsystemd is used when found (else the plain
# socket activation and notify protocols). Integration tests in
# tests/integration/ start the real daemon and join `make check`.

DAEMON_TEXT_SRC := daemon/fonts.c daemon/request_text.c
DAEMON_SRC := $(filter-out daemon/gpio.c $(DAEMON_TEXT_SRC) daemon/request_text_off.c,\
		$(wildcard daemon/*.c)) daemon/backends/mem.c daemon/backends/spec.c
DAEMON_CPPFLAGS :=
DAEMON_LIBS :=

ifeq ($(call have,libdrm),1)
DAEMON_SRC += daemon/backends/drm.c
DAEMON_CPPFLAGS += -DHAVE_DRM $(shell $(PKG_CONFIG) --cflags libdrm)
DAEMON_LIBS += $(shell $(PKG_CONFIG) --libs libdrm)
else
$(info rasterd: libdrm not found (install libdrm-dev); building without the drm backend)
endif
ifneq ($(wildcard /usr/include/linux/fb.h),)
DAEMON_SRC += daemon/backends/fbdev.c daemon/backends/fbdev_format.c
DAEMON_CPPFLAGS += -DHAVE_FBDEV
else
$(info rasterd: no linux/fb.h (install linux-libc-dev); building without the fbdev backend)
endif
# gud (USB displays) when pkg-config finds libusb-1.0 and liblz4; its flush plan
# (gud_flush.c) is pure and serves the bench and the tests too.
ifeq ($(call have,libusb-1.0)$(call have,liblz4),11)
HAVE_GUD := 1
GUD_CFLAGS := $(shell $(PKG_CONFIG) --cflags libusb-1.0 liblz4)
GUD_LIBS := $(shell $(PKG_CONFIG) --libs libusb-1.0 liblz4)
DAEMON_SRC += daemon/backends/gud.c daemon/backends/gud_device.c daemon/backends/gud_flush.c
DAEMON_CPPFLAGS += -DHAVE_GUD $(GUD_CFLAGS)
DAEMON_LIBS += $(GUD_LIBS)
else
$(info rasterd: libusb-1.0 or liblz4 not found (install libusb-1.0-0-dev liblz4-dev); building without the gud backend)
endif
ifeq ($(call have,libsystemd),1)
DAEMON_CPPFLAGS += -DHAVE_LIBSYSTEMD $(shell $(PKG_CONFIG) --cflags libsystemd)
DAEMON_LIBS += $(shell $(PKG_CONFIG) --libs libsystemd)
endif
# Fonts and text (text/text.mk's engine) when it is built; else the text
# requests are refused as not handled.
ifeq ($(HAVE_TEXT),1)
DAEMON_SRC += $(DAEMON_TEXT_SRC)
DAEMON_TEXT_OBJ := $(DAEMON_TEXT_SRC:%.c=$(B)/%.o)
DAEMON_TEXT_LIBS := $(TEXT_LIB) $(RASTER_LIB) $(TEXT_LIBS)
DAEMON_LIBS += $(DAEMON_TEXT_LIBS)
$(DAEMON_TEXT_OBJ): CPPFLAGS += $(TEXT_CFLAGS)
else
DAEMON_SRC += daemon/request_text_off.c
DAEMON_TEXT_OBJ := $(B)/daemon/request_text_off.o
DAEMON_TEXT_LIBS :=
endif
# GPIO lines (daemon/gpio.c, the one file calling libgpiod) when pkg-config finds it.
ifeq ($(call have,libgpiod),1)
DAEMON_SRC += daemon/gpio.c
DAEMON_CPPFLAGS += -DHAVE_GPIOD $(shell $(PKG_CONFIG) --cflags libgpiod)
DAEMON_LIBS += $(shell $(PKG_CONFIG) --libs libgpiod)
else
$(info rasterd: libgpiod not found (install libgpiod-dev); building without the --gpio-* options)
endif

DAEMON_OBJ := $(DAEMON_SRC:%.c=$(B)/%.o)
$(DAEMON_OBJ): CPPFLAGS += $(DAEMON_CPPFLAGS)
$(B)/daemon/main.o: CPPFLAGS += -DRASTERD_VERSION='"$(VERSION)"'

$(B)/rasterd: $(DAEMON_OBJ) $(PROTO_LIB) $(RASTER_LIB) $(filter %.a,$(DAEMON_TEXT_LIBS))
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $(DAEMON_OBJ) $(PROTO_LIB) $(RASTER_LIB) $(DAEMON_LIBS) -lm

all: $(B)/rasterd

install: $(B)/rasterd
	install -D -m 0755 $(B)/rasterd $(DESTDIR)$(BINDIR)/rasterd

# Integration tests: each tests/integration/test_*.c is a program linked with
# the other files there (the harness), the oracle, proto and the rasterizer.
INTEG_TESTS  := $(wildcard tests/integration/test_*.c)
# The text ones need the text engine (text/text.mk).
INTEG_TEXT   := $(wildcard tests/integration/test_*_text.c)
INTEG_TESTS  := $(if $(HAVE_TEXT),$(INTEG_TESTS),$(filter-out $(INTEG_TEXT),$(INTEG_TESTS)))
INTEG_HELPER := $(filter-out $(INTEG_TESTS),$(wildcard tests/integration/*.c))
INTEG_BIN    := $(INTEG_TESTS:tests/integration/%.c=$(B)/tests/integration/%)
INTEG_DEPS   := $(INTEG_HELPER:%.c=$(B)/%.o) $(B)/daemon/band.o \
		$(patsubst %.c,$(B)/%.o,$(wildcard tests/oracle/*.c)) \
		$(PROTO_LIB) $(RASTER_LIB)
CHECK_PROGS  += $(INTEG_BIN)

$(B)/tests/integration/%.o: CPPFLAGS += -Itests -Itests/oracle -DRASTERD_BIN='"$(abspath $(B)/rasterd)"'
# Objects first, the libraries after them (a daemon object a test adds needs them too).
$(B)/tests/integration/%: $(B)/tests/integration/%.o $(INTEG_DEPS)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $(filter %.o,$^) $(filter %.a,$^) -lm

# The ones that drive the daemon through the client library link it too.
$(B)/tests/integration/test_daemon_librasterd: $(B)/librasterd.a
$(B)/tests/integration/test_daemon_client_api: $(B)/librasterd.a
$(B)/tests/integration/test_daemon_librasterd_buffers: $(B)/librasterd.a
# The panel one also runs $(B)/rasterctl.
$(B)/tests/integration/test_daemon_librasterd_panel.o: CPPFLAGS += \
	-DRASTERCTL_BIN='"$(abspath $(B)/rasterctl)"'
$(B)/tests/integration/test_daemon_librasterd_panel: $(B)/librasterd.a | $(B)/rasterctl
# The rasterctl one runs $(B)/rasterctl and reads its PNGs with libpng.
$(B)/tests/integration/test_daemon_rasterctl.o: CPPFLAGS += \
	-DRASTERCTL_BIN='"$(abspath $(B)/rasterctl)"' $(PNG_CFLAGS)
$(B)/tests/integration/test_daemon_rasterctl: $(B)/tests/integration/test_daemon_rasterctl.o \
		$(INTEG_DEPS) $(B)/librasterd.a | $(B)/rasterctl
	$(CC) $(LDFLAGS) -o $@ $^ $(PNG_LIBS) -lm
# The server-info one compares the daemon's answer with the build's VERSION and runs rasterctl.
$(B)/tests/integration/test_daemon_server_info.o: CPPFLAGS += -DMAKE_VERSION='"$(VERSION)"' \
	-DRASTERCTL_BIN='"$(abspath $(B)/rasterctl)"'
$(B)/tests/integration/test_daemon_server_info: $(B)/librasterd.a | $(B)/rasterctl
# The ones of long draws check their geometry with the daemon's cost model (and the texture
# one the parts its textures' work is split into).
$(B)/tests/integration/test_daemon_bands: $(B)/daemon/band.o
$(B)/tests/integration/test_daemon_buffers: $(B)/daemon/band.o
$(B)/tests/integration/test_daemon_texture: $(B)/daemon/band.o $(B)/daemon/textures.o $(B)/daemon/memfd.o
$(B)/tests/integration/test_daemon_mesh: $(B)/tests/integration/test_daemon_mesh.o \
		$(B)/daemon/band.o $(INTEG_DEPS)
	$(CC) $(LDFLAGS) -o $@ $^ -lm

# The text one draws with the engine in its own process too, to compare.
ifeq ($(HAVE_TEXT),1)
$(B)/tests/integration/test_daemon_text: $(B)/tests/integration/test_daemon_text.o $(INTEG_DEPS) \
		$(TEXT_LIB)
	$(CC) $(LDFLAGS) -o $@ $(filter %.o,$^) $(TEXT_LIB) $(PROTO_LIB) $(RASTER_LIB) $(TEXT_LIBS) -lm
endif

check: $(INTEG_BIN) $(B)/rasterd

# make demo: build, run the daemon on a memory framebuffer in a temporary
# directory, draw examples/demo.c's scene and save it as demo.png with
# rasterctl. Missing build packages are installed when root (else named).
.PHONY: demo
demo:
	@$(PKG_CONFIG) --exists libpng 2>/dev/null || .ci/deps build
	$(MAKE) $(B)/rasterd $(B)/rasterctl $(B)/examples/demo
	@sh examples/demo.sh $(B)

# The demo reads its logo with rasterctl's PNG reader.
$(B)/examples/demo: $(B)/examples/demo.o $(B)/client/rasterctl/pngin.o $(B)/librasterd.a
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $^ $(PNG_LIBS) -lm

all: $(B)/examples/demo

# Unit tests of daemon modules link the module under test.
$(B)/tests/test_damage: $(B)/daemon/damage.o
$(B)/tests/test_band: $(B)/daemon/band.o
$(B)/tests/test_band16: $(B)/daemon/band.o
$(B)/tests/test_workers: $(B)/daemon/workers.o
$(B)/tests/test_stripes: $(B)/daemon/stripes.o $(B)/daemon/workers.o
$(B)/tests/test_convert: $(B)/daemon/convert.o
$(B)/tests/test_textures: $(B)/daemon/textures.o $(B)/daemon/memfd.o
# The panel's: its words, its sysfs backlight, its logic over a fake GPIO table and backend.
$(B)/tests/test_gpio_spec: $(B)/daemon/gpio_spec.o
$(B)/tests/test_sysfs_backlight: $(B)/daemon/sysfs_backlight.o $(B)/daemon/log.o
$(B)/tests/test_panel: $(B)/daemon/panel.o $(B)/daemon/sysfs_backlight.o $(B)/daemon/log.o

# The transport's and the requests' unit tests link the daemon objects they
# drive, ahead of the libraries those use.
DAEMON_SESSION_OBJ := $(addprefix $(B)/daemon/,session.o request.o snapshot.o conn.o band.o \
		       layer.o buffers.o compositor.o convert.o damage.o log.o \
		       memfd.o textures.o request_texture.o request_buffers.o request_panel.o panel.o \
		       stripes.o workers.o \
		       sysfs_backlight.o) $(DAEMON_TEXT_OBJ)
$(B)/tests/test_conn: $(B)/tests/unit/test_conn.o $(B)/daemon/conn.o $(B)/daemon/log.o $(PROTO_LIB)
	$(CC) $(LDFLAGS) -o $@ $^ -lm
# With the text engine the requests' test draws a TEXT too.
ifeq ($(HAVE_TEXT),1)
$(B)/tests/unit/test_request.o: CPPFLAGS += -DHAVE_TEXT
endif
$(B)/tests/test_request: $(B)/tests/unit/test_request.o $(DAEMON_SESSION_OBJ) $(PROTO_LIB) \
		$(RASTER_LIB) $(filter %.a,$(DAEMON_TEXT_LIBS))
	$(CC) $(LDFLAGS) -o $@ $(filter %.o,$^) $(PROTO_LIB) $(RASTER_LIB) $(DAEMON_TEXT_LIBS) -lm
$(B)/tests/test_request_panel: $(B)/tests/unit/test_request_panel.o $(DAEMON_SESSION_OBJ) \
		$(PROTO_LIB) $(RASTER_LIB) $(filter %.a,$(DAEMON_TEXT_LIBS))
	$(CC) $(LDFLAGS) -o $@ $(filter %.o,$^) $(PROTO_LIB) $(RASTER_LIB) $(DAEMON_TEXT_LIBS) -lm
$(B)/tests/test_compositor: $(B)/daemon/compositor.o $(B)/daemon/layer.o $(B)/daemon/buffers.o \
	$(B)/daemon/damage.o $(B)/daemon/convert.o $(B)/daemon/workers.o
# spec.o needs proto after it: the library is linked before these objects.
$(B)/tests/test_backend: $(B)/daemon/backends/spec.o $(B)/daemon/log.o $(B)/proto/proto.o
$(B)/tests/test_layer: $(B)/daemon/layer.o $(B)/daemon/buffers.o $(B)/daemon/damage.o
$(B)/tests/test_buffers: $(B)/daemon/buffers.o
ifeq ($(HAVE_GUD),1)
$(B)/tests/test_gud_flush: $(B)/daemon/backends/gud_flush.o $(B)/daemon/convert.o \
	$(B)/daemon/damage.o $(B)/proto/proto.o
$(B)/tests/test_gud_flush: TEST_LDLIBS += $(GUD_LIBS)
$(B)/tests/unit/test_gud_flush.o: CPPFLAGS += $(GUD_CFLAGS) -Idaemon/backends
endif
# The fuzzed transport links the daemon's objects, the text engine's among them.
$(B)/fuzz/replay-conn $(B)/fuzz/fuzz-conn: $(filter %.a,$(DAEMON_TEXT_LIBS))
