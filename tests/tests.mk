# SPDX-License-Identifier: MIT
# Every tests/unit/test_*.c is one test program linked with the oracle, the
# rasterizer and (when built) proto and the client library. Integration tests
# live in tests/integration/ and are added to CHECK_PROGS by their fragment.
#
# make check runs CHECK_PROGS TEST_JOBS at a time (default 2, the build
# machine's cores), then CHECK_SERIAL one at a time: the programs that
# measure latency against a bound, which other tests running beside them
# would make miss it. Those are the hostile-client tests of
# tests/hostile/ (the probe's frames must reach the screen within 250 ms);
# everything else starts its daemons on sockets in a directory of its own
# (tests/integration/harness.c, mkdtemp) and may run beside anything. A
# program still running after TEST_TIMEOUT seconds (default 300) is killed
# and counted as failed. See tests/run.
ORACLE_SRC := $(wildcard tests/oracle/*.c)
ORACLE_OBJ := $(ORACLE_SRC:%.c=$(B)/%.o)
UNIT_SRC   := $(wildcard tests/unit/test_*.c)
# The gud flush plan's test needs the gud backend's libraries (daemon/daemon.mk).
UNIT_SRC   := $(if $(HAVE_GUD),$(UNIT_SRC),$(filter-out tests/unit/test_gud_flush.c,$(UNIT_SRC)))
# Tests of optional parts not built here (text/text.mk without its libraries).
UNIT_SRC   := $(filter-out $(UNIT_SKIP),$(UNIT_SRC))
UNIT_BIN   := $(UNIT_SRC:tests/unit/%.c=$(B)/tests/%)
TEST_LIBS  ?=
CHECK_PROGS += $(UNIT_BIN) tests/check-rasterd-h
CHECK_SERIAL ?=
TEST_JOBS    ?= 2
TEST_TIMEOUT ?= 300

# Test objects are kept, so that a second make check builds nothing.
.SECONDARY:

# Objects first, the libraries after them, so that a module a test links
# (added as a prerequisite elsewhere) finds what it needs in them; then the
# system libraries a test names in its own TEST_LDLIBS.
$(B)/tests/%: $(B)/tests/unit/%.o $(ORACLE_OBJ) $(TEST_LIBS) $(RASTER_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $(filter %.o,$^) $(filter %.a,$^) -lm $(TEST_LDLIBS)

# The allow-list test links the daemon's access.c (and the log it writes to).
$(B)/tests/test_access: $(B)/daemon/access.o $(B)/daemon/log.o

check: $(UNIT_BIN)
	@TEST_JOBS=$(TEST_JOBS) TEST_TIMEOUT=$(TEST_TIMEOUT) tests/run $(CHECK_PROGS) -- $(CHECK_SERIAL)

# The gud backend against a fake display that libusb sees through umockdev
# (tests/umockdev/): each test_*.c is linked with the fake and the daemon's
# gud objects, and run under umockdev's preload library by a wrapper script
# of the same name, so that only these programs carry it. ASan must not
# insist on coming first in the library list there (the preload library
# does); valgrind runs them through the same script (check-valgrind).
ifeq ($(HAVE_GUD)$(call have,umockdev-1.0),11)
UMOCKDEV_TESTS  := $(wildcard tests/umockdev/test_*.c)
UMOCKDEV_HELPER := $(filter-out $(UMOCKDEV_TESTS),$(wildcard tests/umockdev/*.c))
UMOCKDEV_BIN    := $(UMOCKDEV_TESTS:tests/umockdev/%.c=$(B)/tests/umockdev/%.bin)
UMOCKDEV_RUN    := $(UMOCKDEV_TESTS:tests/umockdev/%.c=$(B)/tests/umockdev/%)
UMOCKDEV_CFLAGS := $(shell $(PKG_CONFIG) --cflags umockdev-1.0) $(GUD_CFLAGS)
UMOCKDEV_LIBS   := $(shell $(PKG_CONFIG) --libs umockdev-1.0) $(GUD_LIBS)
UMOCKDEV_DAEMON := $(addprefix $(B)/daemon/,backends/gud.o backends/gud_device.o \
		   backends/gud_flush.o backends/spec.o convert.o damage.o log.o)
CHECK_PROGS     += $(UMOCKDEV_RUN)

$(B)/tests/umockdev/%.o: CPPFLAGS += $(UMOCKDEV_CFLAGS)
$(B)/tests/umockdev/%.bin: $(B)/tests/umockdev/%.o $(UMOCKDEV_HELPER:%.c=$(B)/%.o) \
		$(UMOCKDEV_DAEMON) $(PROTO_LIB) $(RASTER_LIB)
	$(CC) $(LDFLAGS) -o $@ $(filter %.o,$^) $(filter %.a,$^) $(UMOCKDEV_LIBS) -lm
# The one that starts the real daemon on the gud backend uses the integration harness.
$(B)/tests/umockdev/test_daemon_gud.o: CPPFLAGS += -Itests/integration \
	-DRASTERD_BIN='"$(abspath $(B)/rasterd)"'
$(B)/tests/umockdev/test_daemon_gud.bin: $(INTEG_DEPS) | $(B)/rasterd
$(B)/tests/umockdev/%: $(B)/tests/umockdev/%.bin
	printf '#!/bin/sh\nexec env ASAN_OPTIONS=$${ASAN_OPTIONS:+$$ASAN_OPTIONS:}verify_asan_link_order=0 \\\n\tLD_PRELOAD=libumockdev-preload.so.0$${LD_PRELOAD:+:$$LD_PRELOAD} $${UMOCKDEV_WRAPPER:-} %s "$$@"\n' \
		'$(abspath $<)' >$@
	chmod +x $@

check: $(UMOCKDEV_RUN)
else
$(info rasterd: umockdev-1.0 not found (install umockdev libumockdev-dev); the gud backend's umockdev tests are skipped)
endif

# make check-valgrind runs them under memcheck too, through their scripts,
# with definedness checks off: the bytes the fake hands back through
# umockdev's preload library (every IN transfer's data) reach libusb in a
# way memcheck does not see as written, so each would be reported as
# uninitialised; invalid accesses and leaks are still errors.
ifeq ($(HAVE_GUD)$(call have,umockdev-1.0),11)
.PHONY: check-valgrind-umockdev
check-valgrind-umockdev: $(UMOCKDEV_RUN)
	@UMOCKDEV_WRAPPER="$(VALGRIND) --undef-value-errors=no \
		--suppressions=$(abspath tests/umockdev/valgrind.supp)" TEST_JOBS=$(TEST_JOBS) \
		TEST_TIMEOUT=600 tests/run $(UMOCKDEV_RUN)
check-valgrind: check-valgrind-umockdev
endif

# Unit tests of code with an AVX-512 path beside its AVX2 one: valgrind's
# CPU has no AVX-512, so under it they take, and test, the AVX2 path that
# an AVX-512 machine never reaches (check-valgrind runs them so).
VALGRIND_UNITS := $(B)/tests/valgrind/test_blend $(B)/tests/valgrind/test_coverage \
		  $(B)/tests/valgrind/test_fill_band
$(B)/tests/valgrind/%: $(B)/tests/%
	@mkdir -p $(@D)
	printf '#!/bin/sh\nexec %s %s "$$@"\n' '$(VALGRIND)' '$(abspath $<)' >$@
	chmod +x $@

.PHONY: check-valgrind-units
check-valgrind-units: $(VALGRIND_UNITS)
	@TEST_JOBS=$(TEST_JOBS) TEST_TIMEOUT=600 tests/run $(VALGRIND_UNITS)
check-valgrind: check-valgrind-units
