# SPDX-License-Identifier: MIT
# Fuzzing: five libFuzzer targets (fuzz/fuzz_*.c) with seed corpora in
# fuzz/corpus/NAME and every crash ever found in fuzz/regressions/NAME.
#   make fuzz [FUZZ_TIME=s]  each target for FUZZ_TIME seconds (default 60),
#                            in build-fuzz with clang, ASan and UBSan
#   make fuzz-ci             the same for 60 s each, one test per target
# A conn input taking over FUZZ_TIMEOUT seconds (default 10) fails the target
# like a crash does: a slow input is a hole in the daemon's cost bounds
# (the other targets fail past 25 s, a hang; see fuzz/run).
# make check replays the corpora and regressions through the same entry
# points, linked with fuzz/replay.c instead of libFuzzer.
FUZZ_TARGETS := proto conn raster scene png
FUZZ_TIME    ?= 60
FUZZ_TIMEOUT ?= 10
FUZZ_FLAGS   := -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined \
		-fno-sanitize-recover=all

FUZZ_DEPS_proto  := $(PROTO_LIB)
FUZZ_DEPS_conn   := $(filter-out $(B)/daemon/main.o,$(DAEMON_OBJ)) $(PROTO_LIB) $(RASTER_LIB)
FUZZ_DEPS_raster := $(RASTER_LIB)
FUZZ_DEPS_scene  := $(B)/client/rasterctl/scene.o $(B)/client/rasterctl/words.o $(B)/client/rasterctl/color.o $(PROTO_LIB)
FUZZ_DEPS_png    := $(B)/client/rasterctl/pngin.o
FUZZ_LIBS        := $(DAEMON_LIBS) -lm
FUZZ_LIBS_png    := $(PNG_LIBS) $(ZLIB_LIBS)

FUZZ_REPLAY := $(FUZZ_TARGETS:%=$(B)/fuzz/replay-%)
CHECK_PROGS += $(FUZZ_REPLAY)
check: $(FUZZ_REPLAY)

$(B)/fuzz/replay-%.o: fuzz/replay.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) \
		-DFUZZ_DIRS='"$(abspath fuzz/corpus/$*):$(abspath fuzz/regressions/$*)"' -c -o $@ $<

# Per target: the replay program, and the libFuzzer one (only meaningful in
# a tree built with FUZZ_FLAGS, see the fuzz target).
# The archives among FUZZ_LIBS (the text engine's, with the daemon's
# libraries) are built first, whoever links them.
define FUZZ_RULES
$(B)/fuzz/replay-$(1): $(B)/fuzz/fuzz_$(1).o $(B)/fuzz/replay-$(1).o $(FUZZ_DEPS_$(1)) \
		| $(filter %.a,$(FUZZ_LIBS))
	$$(CC) $$(LDFLAGS) -o $$@ $$^ $$(FUZZ_LIBS) $$(FUZZ_LIBS_$(1))

$(B)/fuzz/fuzz-$(1): $(B)/fuzz/fuzz_$(1).o $(FUZZ_DEPS_$(1)) | $(filter %.a,$(FUZZ_LIBS))
	$$(CC) $$(LDFLAGS) -fsanitize=fuzzer -o $$@ $$^ $$(FUZZ_LIBS) $$(FUZZ_LIBS_$(1))
endef
$(foreach t,$(FUZZ_TARGETS),$(eval $(call FUZZ_RULES,$(t))))

.PHONY: fuzz fuzz-ci fuzz-run
fuzz:
	@.ci/deps fuzz
	$(MAKE) B=build-fuzz CC=clang CFLAGS="$(FUZZ_FLAGS)" \
		LDFLAGS="-fsanitize=address,undefined" fuzz-run

fuzz-ci:
	$(MAKE) fuzz FUZZ_TIME=60

fuzz-run: $(FUZZ_TARGETS:%=$(B)/fuzz/fuzz-%)
	@FUZZ_TIMEOUT=$(FUZZ_TIMEOUT) fuzz/run $(FUZZ_TIME) $(B)/fuzz $(FUZZ_TARGETS)

CI_SUITES += fuzz-ci
