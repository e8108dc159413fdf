# SPDX-License-Identifier: MIT
# Hostile clients, access control and faults against the real daemon
# (tests/hostile/test_*.c, with the integration harness, the probe in
# tests/hostile/probe.c and the measuring of an attack in
# tests/hostile/attack.c, its checks against the bounds in
# tests/hostile/attack_check.h); they join make check. The soak test is
# tests/hostile/soak.c: 32 clients x 10,000 frames in make check, x 100,000
# in make soak. The hostile tests time the probe's frames, so make check
# runs them one at a time after the rest (CHECK_SERIAL, tests/tests.mk); the
# soak has no bound on time and runs beside the others.
#   make check-valgrind   the integration and hostile tests with the daemon
#                         under valgrind memcheck: any error or leak fails
HOSTILE_TESTS  := $(wildcard tests/hostile/test_*.c)
# The text one needs the daemon built with text (text/text.mk).
HOSTILE_TESTS  := $(if $(HAVE_TEXT),$(HOSTILE_TESTS),$(filter-out tests/hostile/test_hostile_text.c,$(HOSTILE_TESTS)))
HOSTILE_BIN    := $(HOSTILE_TESTS:tests/hostile/%.c=$(B)/tests/hostile/%)
HOSTILE_DEPS   := $(B)/tests/hostile/probe.o $(B)/tests/hostile/attack.o $(INTEG_DEPS)
# The generator of adversarial requests (tests/hostile/gen.c) serves its own test only.
$(B)/tests/hostile/test_hostile_generated: $(B)/tests/hostile/gen.o
SOAK_BIN       := $(B)/tests/hostile/soak
CHECK_PROGS    += $(SOAK_BIN)
CHECK_SERIAL   += $(HOSTILE_BIN)

$(B)/tests/hostile/%.o: CPPFLAGS += -Itests -Itests/integration \
	-DRASTERD_BIN='"$(abspath $(B)/rasterd)"'
$(B)/tests/hostile/%: $(B)/tests/hostile/%.o $(HOSTILE_DEPS)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $^ -lm

# The text one times the engine's layouts in its own process too.
ifeq ($(HAVE_TEXT),1)
$(B)/tests/hostile/test_hostile_text: $(B)/tests/hostile/test_hostile_text.o $(HOSTILE_DEPS) \
		$(TEXT_LIB)
	$(CC) $(LDFLAGS) -o $@ $(filter %.o,$^) $(TEXT_LIB) $(PROTO_LIB) $(RASTER_LIB) $(TEXT_LIBS) -lm
endif

check: $(HOSTILE_BIN) $(SOAK_BIN) $(B)/rasterd

.PHONY: soak check-valgrind
soak: $(SOAK_BIN) $(B)/rasterd
	@RASTERD_SOAK_FRAMES=100000 tests/run $(SOAK_BIN)

VALGRIND := valgrind --quiet --vgdb=no --error-exitcode=99 --leak-check=full \
	--show-leak-kinds=definite,indirect,possible \
	--errors-for-leak-kinds=definite,indirect,possible
# A daemon under valgrind is slow: each program may take 1200 s (at a load
# of 8-10 test_hostile_bounds took over 600 s).
check-valgrind: $(INTEG_BIN) $(HOSTILE_BIN) $(B)/rasterd
	@.ci/deps check
	@RASTERD_WRAPPER="$(VALGRIND)" TEST_JOBS=$(TEST_JOBS) TEST_TIMEOUT=1200 \
		tests/run $(INTEG_BIN) -- $(HOSTILE_BIN)

CI_SUITES += check-sanitize
CI_SUITES += check-valgrind
