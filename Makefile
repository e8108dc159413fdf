# SPDX-License-Identifier: MIT
# rasterd — plain GNU make. Each area has its own fragment (*.mk) included below.
# Build products go to $(B) so that sanitizer builds sit beside normal ones.

B        ?= build
CC       ?= cc
PREFIX   ?= /usr/local
DESTDIR  ?=
CFLAGS   ?= -O2 -g
WARN      = -std=c11 -Wall -Wextra -Wpedantic -Werror -Wshadow -Wvla
CPPFLAGS += -D_GNU_SOURCE -MMD -MP -Iproto -Iraster/include
ALL_CFLAGS = $(WARN) $(CFLAGS)
PKG_CONFIG ?= pkg-config
OBJCOPY  ?= objcopy
# One version for the daemon, the library's rasterd.pc and rasterctl.
VERSION  := 0.1.0

# Anything but clean first makes sure the build's Debian packages are there
# (installing them as root, else naming them), so that a fresh machine needs
# only make. Targets that need more (bench, fuzz) ask for their group; the
# test suites' group and the VM targets' are installed here, since what the
# tests use (pytest, mandoc, umockdev) and libdrm decide what is built and run.
ifneq ($(filter-out clean deps-%,$(or $(MAKECMDGOALS),all)),)
ifneq ($(shell .ci/deps build $(if $(filter check%,$(MAKECMDGOALS)),check) \
	$(if $(filter check-vm% bench-vm vm-initrd,$(MAKECMDGOALS)),vm) >&2; \
	echo $$?),0)
$(error missing build packages, see above)
endif
endif

# Optional libraries: HAVE_<NAME> is 1 when pkg-config finds them.
have = $(shell $(PKG_CONFIG) --exists $(1) 2>/dev/null && echo 1)

.PHONY: all check check-sanitize clean install deps-%
all:

# Install (as root) or name the Debian packages a group of targets needs.
deps-%:
	@.ci/deps $*

$(B)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) -c -o $@ $<

# Whose headers each part may include, beyond proto/ and raster's public
# face: the daemon its own, the client library and rasterctl the library's;
# the tests, fuzzers, benchmarks, the VM tools and the example everything.
$(B)/daemon/%.o: CPPFLAGS += -Idaemon
$(B)/client/%.o $(B)/pic/client/%.o: CPPFLAGS += -Iclient
$(B)/tests/%.o $(B)/fuzz/%.o $(B)/bench/%.o $(B)/vm/%.o $(B)/examples/%.o: CPPFLAGS += -Idaemon -Iclient

include raster/raster.mk
include $(wildcard text/text.mk proto/proto.mk daemon/daemon.mk client/client.mk tests/tests.mk bench/bench.mk systemd/systemd.mk vm/vm.mk \
	fuzz/fuzz.mk tests/hostile/hostile.mk tests/cross/cross.mk man/man.mk python/python.mk tests/package/package.mk)

# The whole suite built with ASan and UBSan in its own tree.
check-sanitize:
	$(MAKE) B=build-san CC=clang \
		CFLAGS="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all" \
		LDFLAGS="-fsanitize=address,undefined" check

clean:
	rm -rf build build-san

# The compilers' dependency files (not the package build's tree, whose
# sysusers.d is a directory).
-include $(shell find $(B) -path $(B)/package -prune -o -type f -name '*.d' -print 2>/dev/null)
