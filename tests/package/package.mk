# SPDX-License-Identifier: MIT
# make check-deb: build the Debian packages (debian/) from a copy of the
# tree, lint them, install them in a fresh debootstrap root and draw through
# what was installed (tests/package/check-deb). Root only; a CI suite.
.PHONY: check-deb
CI_SUITES += check-deb
check-deb:
	@.ci/deps build package
	@PACKAGE_OUT=$(B)/package TEST_TIMEOUT=1800 tests/run tests/package/check-deb
