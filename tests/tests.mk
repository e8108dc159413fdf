# SPDX-License-Identifier: MIT
# Every tests/unit/test_*.c is one test program linked with the oracle, the
# rasterizer and (when built) proto and the client library. Integration tests
# live in tests/integration/ and are added to CHECK_PROGS by their fragment.
ORACLE_SRC := $(wildcard tests/oracle/*.c)
ORACLE_OBJ := $(ORACLE_SRC:%.c=$(B)/%.o)
UNIT_SRC   := $(wildcard tests/unit/test_*.c)
UNIT_BIN   := $(UNIT_SRC:tests/unit/%.c=$(B)/tests/%)
TEST_LIBS  ?=
CHECK_PROGS += $(UNIT_BIN)

$(B)/tests/%: $(B)/tests/unit/%.o $(ORACLE_OBJ) $(TEST_LIBS) $(RASTER_LIB)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $^ -lm

check: $(UNIT_BIN)
	@tests/run $(CHECK_PROGS)
