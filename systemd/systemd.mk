# SPDX-License-Identifier: MIT
# systemd units (ExecStart filled in with BINDIR at install) and the sysusers.d entry
# for the rasterd account. systemd/verify-units and systemd/security-score
# (in `make check`, or alone as `make check-systemd`) run systemd-analyze
# verify and security when it is installed.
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

# systemd-analyze verify, and the installed service's exposure level
# (systemd-analyze security), as tests of `make check`.
CHECK_PROGS += systemd/verify-units systemd/security-score
check-systemd:
	@systemd/verify-units
	@systemd/security-score
