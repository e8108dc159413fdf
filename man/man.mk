# SPDX-License-Identifier: MIT
# The manual pages (mdoc, one source each, installed as they are) and their
# test: man/check-man lints them with mandoc and man --warnings, checks
# them against the built programs and the sources, and runs check-layouts
# (man/check-layouts.c) on the protocol page's tables; man/test-check-man
# shows that it fails when a page falls behind. Both run in `make check`
# (or alone as `make check-man`) through wrappers in $(B)/man that name this
# build's rasterd and rasterctl.
MANDIR ?= $(PREFIX)/share/man
MAN_PAGES := man/rasterctl.1 man/librasterd.3 man/rasterd-protocol.7 man/rasterd.8
MAN_CHECKS := $(B)/man/check-man $(B)/man/test-check-man

install: install-man
.PHONY: install-man check-man
install-man:
	install -d $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man3 \
		$(DESTDIR)$(MANDIR)/man7 $(DESTDIR)$(MANDIR)/man8
	install -m 0644 man/rasterctl.1 $(DESTDIR)$(MANDIR)/man1/rasterctl.1
	install -m 0644 man/librasterd.3 $(DESTDIR)$(MANDIR)/man3/librasterd.3
	install -m 0644 man/rasterd-protocol.7 $(DESTDIR)$(MANDIR)/man7/rasterd-protocol.7
	install -m 0644 man/rasterd.8 $(DESTDIR)$(MANDIR)/man8/rasterd.8

# check-layouts holds rasterd-protocol.7's layout tables to proto.h's structs.
$(B)/man/check-layouts: $(B)/man/check-layouts.o
	$(CC) $(LDFLAGS) -o $@ $<

# A wrapper runs the script of the same name with this build's programs.
$(MAN_CHECKS): $(B)/man/%: man/% | $(B)/rasterd $(B)/rasterctl $(B)/man/check-layouts
	@mkdir -p $(dir $@)
	printf '#!/bin/sh\nexec %s %s %s %s %s\n' '$(abspath $<)' '$(abspath $(B)/rasterd)' \
		'$(abspath $(B)/rasterctl)' '$(abspath .)' '$(abspath $(B)/man/check-layouts)' >$@
	chmod +x $@

CHECK_PROGS += $(MAN_CHECKS)
check: $(MAN_CHECKS)
check-man: $(MAN_CHECKS)
	@tests/run $(MAN_CHECKS)
