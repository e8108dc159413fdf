# SPDX-License-Identifier: MIT
# The rasterizer benchmark, build/bench/rasterbench. cairo is its peer and a
# bench-only dependency: when pkg-config cannot find it, `make deps-bench`
# installs it (as root) or says how. `make bench` runs every part and writes
# $(B)/bench/bench.txt, accuracy.csv and accuracy.png (with gnuplot);
# `make bench-quick` runs a reduced set in under 30 s.
BENCH_SRC := $(filter-out bench/gud.c,$(wildcard bench/*.c))
BENCH_BIN := $(B)/bench/rasterbench
BENCH_OUT := $(B)/bench
# The text part (bench/text.c) needs the text engine (text/text.mk) and
# cairo-ft, which comes with cairo; without the engine it is left out.
ifeq ($(HAVE_TEXT),1)
BENCH_CAIRO := cairo cairo-ft
$(B)/bench/main.o: CPPFLAGS += -DHAVE_TEXT
$(B)/bench/text.o: CPPFLAGS += $(TEXT_CFLAGS)
else
BENCH_CAIRO := cairo
BENCH_SRC := $(filter-out bench/text.c,$(BENCH_SRC))
endif
BENCH_OBJ := $(BENCH_SRC:%.c=$(B)/%.o)
# Deferred: evaluated after deps-bench may have installed cairo.
CAIRO_CFLAGS = $(shell $(PKG_CONFIG) --cflags $(BENCH_CAIRO) 2>/dev/null)
CAIRO_LIBS = $(shell $(PKG_CONFIG) --libs $(BENCH_CAIRO) 2>/dev/null)

$(BENCH_OBJ): CPPFLAGS += -I. $(CAIRO_CFLAGS)

# The cost part times the daemon's cost model (band.c) and texture work (textures.c).
$(BENCH_BIN): $(BENCH_OBJ) $(ORACLE_OBJ) $(B)/daemon/band.o $(B)/daemon/textures.o $(B)/daemon/memfd.o \
		$(B)/daemon/workers.o \
		$(PROTO_LIB) $(TEXT_LIB) $(RASTER_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $^ $(CAIRO_LIBS) $(TEXT_LIBS) -lm

.PHONY: bench bench-quick bench-cairo
bench-cairo:
	@$(PKG_CONFIG) --exists cairo 2>/dev/null || $(MAKE) --no-print-directory deps-bench

# Run a command, show its output and keep it in a file, and fail when it fails.
bench_tee = { $(1); echo $$? > $(2).rc; } | tee $(2); exit $$(cat $(2).rc)
# Count the targets met and missed in a bench output file.
bench_tally = echo "bench: $$(grep -c 'pass=yes' $(1)) targets met, $$(grep -c 'pass=no' $(1)) missed"

bench: bench-cairo
	@$(MAKE) --no-print-directory $(BENCH_BIN)
	@$(call bench_tee,$(BENCH_BIN) --csv $(BENCH_OUT)/accuracy.csv,$(BENCH_OUT)/bench.txt)
	@$(call bench_tally,$(BENCH_OUT)/bench.txt)
	@bench/plot $(BENCH_OUT)/accuracy.csv $(BENCH_OUT)/accuracy.png

bench-quick: bench-cairo
	@$(MAKE) --no-print-directory $(BENCH_BIN)
	@$(call bench_tee,$(BENCH_BIN) --quick --csv $(BENCH_OUT)/accuracy-quick.csv,$(BENCH_OUT)/bench-quick.txt)
	@$(call bench_tally,$(BENCH_OUT)/bench-quick.txt)
	@bench/plot $(BENCH_OUT)/accuracy-quick.csv $(BENCH_OUT)/accuracy-quick.png

# The end-to-end bench (bench/e2e/): x11perf on Xvfb against rasterload, a
# librasterd client, on the real daemon; `make bench-e2e` writes e2e.txt.
E2E_OBJ := $(patsubst %.c,$(B)/%.o,$(wildcard bench/e2e/*.c))
E2E_BIN := $(B)/bench/rasterload

$(E2E_BIN): $(E2E_OBJ) $(CLIENT_A)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $^ -lm

.PHONY: bench-e2e
bench-e2e:
	@command -v Xvfb >/dev/null && command -v x11perf >/dev/null || \
		$(MAKE) --no-print-directory deps-bench
	@$(MAKE) --no-print-directory $(E2E_BIN) $(B)/rasterd
	@mkdir -p $(BENCH_OUT)
	@$(call bench_tee,bench/e2e/run $(B),$(BENCH_OUT)/e2e.txt)

# The GUD flush plans (bench/gud.c): rasterd's against the Linux host
# driver's bounding rectangle on the same frames; `make bench-gud` writes
# gud.txt. Needs the gud backend's libraries (libusb-1.0, liblz4).
GUD_BENCH := $(B)/bench/gudbench

$(GUD_BENCH): $(B)/bench/gud.o $(B)/bench/timing.o $(B)/daemon/backends/gud_flush.o \
		$(B)/daemon/convert.o $(B)/daemon/damage.o $(PROTO_LIB) $(RASTER_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $^ -llz4 -lm

.PHONY: bench-gud
bench-gud: $(GUD_BENCH)
	@mkdir -p $(BENCH_OUT)
	@$(call bench_tee,$(GUD_BENCH),$(BENCH_OUT)/gud.txt)
	@$(call bench_tally,$(BENCH_OUT)/gud.txt)
