# SPDX-License-Identifier: MIT
# The wire protocol: encode, decode and validate. Linked into the daemon,
# the client library (which builds its own position-independent copy) and
# the tests.
PROTO_SRC := proto/proto.c
PROTO_LIB := $(B)/libproto.a

$(PROTO_LIB): $(PROTO_SRC:%.c=$(B)/%.o)
	@mkdir -p $(dir $@)
	$(AR) rcs $@ $^

TEST_LIBS += $(PROTO_LIB)
all: $(PROTO_LIB)
