# The rasterizer's, the protocol's and the cost model's unit tests built for
# 64-bit ARM, the boards rasterd is for, and run under qemu-user: there the
# paths that x86 takes in SSE2, AVX2 and AVX-512 are taken in plain C, which
# no x86 run reaches. Only what needs no optional library (pkg-config finds
# none for the cross build).
CROSS_B     := build-arm64
CROSS_TESTS := test_fill test_fill_exact test_fill_exact_convex test_fill_band test_coverage \
	       test_blend test_line test_stencil test_target test_proto_i16 test_band test_band16 \
	       test_polygon16
CROSS_MAKE   = $(MAKE) B=$(CROSS_B) CC=aarch64-linux-gnu-gcc OBJCOPY=aarch64-linux-gnu-objcopy \
	       PKG_CONFIG=/bin/false

.PHONY: check-cross cross-run
check-cross:
	@.ci/deps cross
	@$(CROSS_MAKE) cross-run

# Inside the cross build (B is CROSS_B): each test behind a script that runs it under qemu.
cross-run: $(CROSS_TESTS:%=$(B)/tests/cross/%)
	@TEST_JOBS=$(TEST_JOBS) TEST_TIMEOUT=600 tests/run $^

$(B)/tests/cross/%: $(B)/tests/%
	@mkdir -p $(@D)
	printf '#!/bin/sh\nexec env QEMU_LD_PREFIX=/usr/aarch64-linux-gnu qemu-aarch64 %s "$$@"\n' \
		'$(abspath $<)' >$@
	chmod +x $@

CI_SUITES += check-cross
