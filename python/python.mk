# SPDX-License-Identifier: MIT
# The Python binding (python/): nothing to build; `make check` runs its
# pytest suite against this build's daemon, rasterctl and librasterd.so.1,
# and `make install` puts the package directory where python3 finds it.
#
# PYTHON: an interpreter with pytest (Debian's python3-pytest installs for
# /usr/bin/python3, which another python3 first on PATH may not see).
PYTHON ?= $(if $(wildcard /usr/bin/python3),/usr/bin/python3,python3)
# Debian's python3 searches /usr/lib/python3/dist-packages, and under
# /usr/local lib/python3.X/dist-packages.
PYTHONDIR ?= $(if $(filter /usr,$(PREFIX)),/usr/lib/python3/dist-packages,$(PREFIX)/lib/$(shell \
	$(PYTHON) -c 'import sys; print("python%d.%d" % sys.version_info[:2])')/dist-packages)

PYTHON_PKG := $(wildcard python/rasterd/*.py)
PYTHON_CHECK := $(B)/python/test_python

# A Python process cannot load an ASan-built librasterd.so.1 without
# preloading the sanitizer's runtime, so a sanitizer build leaves the
# Python tests out (the C tests cover the library there).
ifeq ($(findstring -fsanitize,$(CFLAGS) $(LDFLAGS)),)
CHECK_PROGS += $(PYTHON_CHECK)
check: $(PYTHON_CHECK)
else
$(info rasterd: sanitizer build: the Python binding's tests (python/tests) are left out)
endif

# The runner: pytest over python/tests with this build's programs, one TAP
# line per test (python/tests/conftest.py), byte code kept out of the tree.
$(PYTHON_CHECK): python/python.mk $(B)/$(CLIENT_SONAME) $(B)/rasterd $(B)/rasterctl
	@mkdir -p $(dir $@)
	printf '#!/bin/sh\n%s -c "import pytest" 2>/dev/null || {\n\techo "not ok - python tests: %s has no pytest (python3-pytest; or set PYTHON=)"; exit 1; }\n' \
		'$(PYTHON)' '$(PYTHON)' >$@
	printf 'exec env RASTERD_TAP=1 RASTERD_BUILD=%s RASTERD_LIBRARY=%s CC=%s \\\n\tPYTHONPYCACHEPREFIX=%s PYTHONPATH=%s \\\n\t%s -m pytest -p no:cacheprovider -q -rfEs %s "$$@"\n' \
		'$(abspath $(B))' '$(abspath $(B)/$(CLIENT_SONAME))' '$(CC)' \
		'$(abspath $(B)/python/pycache)' '$(abspath python)' '$(PYTHON)' \
		'$(abspath python/tests)' >>$@
	chmod +x $@

install: install-python
.PHONY: install-python
install-python:
	install -d $(DESTDIR)$(PYTHONDIR)/rasterd
	install -m 0644 $(PYTHON_PKG) $(DESTDIR)$(PYTHONDIR)/rasterd/
