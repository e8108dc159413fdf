# SPDX-License-Identifier: MIT
# systemd units (ExecStart filled in with BINDIR at install) and the sysusers.d entry
# for the rasterd account. `make check-systemd` runs systemd-analyze verify
# on units pointing at the build tree, when systemd-analyze is installed.
BINDIR          ?= $(PREFIX)/bin
SYSTEMD_UNITDIR ?= $(PREFIX)/lib/systemd/system
SYSUSERSDIR     ?= $(PREFIX)/lib/sysusers.d

# The units are written at install time, so that ExecStart names the BINDIR given then.
install: install-systemd
.PHONY: install-systemd check-systemd
install-systemd:
	install -d $(DESTDIR)$(SYSTEMD_UNITDIR) $(DESTDIR)$(SYSUSERSDIR)
	sed 's|@BINDIR@|$(BINDIR)|g' systemd/rasterd.service > $(DESTDIR)$(SYSTEMD_UNITDIR)/rasterd.service
	chmod 0644 $(DESTDIR)$(SYSTEMD_UNITDIR)/rasterd.service
	install -m 0644 systemd/rasterd.socket $(DESTDIR)$(SYSTEMD_UNITDIR)/rasterd.socket
	install -m 0644 systemd/rasterd.sysusers $(DESTDIR)$(SYSUSERSDIR)/rasterd.conf

check-systemd: $(B)/rasterd
	@mkdir -p $(B)/systemd-verify
	sed 's|@BINDIR@|$(abspath $(B))|g' systemd/rasterd.service > $(B)/systemd-verify/rasterd.service
	cp systemd/rasterd.socket $(B)/systemd-verify/rasterd.socket
	@if command -v systemd-analyze >/dev/null; then \
		systemd-analyze verify $(B)/systemd-verify/rasterd.socket $(B)/systemd-verify/rasterd.service; \
	else echo "systemd-analyze not installed: units not verified"; fi
