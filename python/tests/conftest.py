# SPDX-License-Identifier: MIT
"""Fixtures: a daemon per test (mem backend, temporary directory) and a
connection to it. With $RASTERD_TAP set, every test's result is also
printed as a TAP line, "ok - NAME" or "not ok - NAME", for tests/run
(in place of pytest's progress letters; its report of failures follows)."""
import os
import sys

import pytest

import support

sys.path.insert(0, support.PYTHON_DIR)
import rasterd  # noqa: E402  (the tree's package; it loads the library at the first connection)

os.environ.setdefault("RASTERD_LIBRARY", support.LIBRARY)


@pytest.fixture
def daemon():
    d = support.Daemon()
    yield d
    d.stop()


@pytest.fixture
def conn(daemon):
    with rasterd.Connection(daemon.socket) as c:
        yield c


def pytest_report_teststatus(report):
    # The TAP lines replace the progress letters (which would start their line).
    if os.environ.get("RASTERD_TAP"):
        if report.when == "call":
            return report.outcome, "", ""
        if report.failed:
            return "error", "", ""
        if report.skipped:
            return "skipped", "", ""
        return "", "", ""
    return None


def _tap(line):
    _terminal.write_line(line)


def pytest_runtest_logreport(report):
    if not os.environ.get("RASTERD_TAP"):
        return
    name = report.nodeid.replace("::", " ")
    if report.when == "call" or (report.when == "setup" and not report.passed):
        if report.passed:
            _tap(f"ok - {name}")
        elif report.skipped:
            reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else ""
            _tap(f"ok - {name} # SKIP {reason}")
        else:
            _tap(f"not ok - {name}")
    elif report.when == "teardown" and report.failed:
        _tap(f"not ok - {name} (teardown)")


def pytest_collectreport(report):
    # A module skipped whole (numpy missing) or one that does not import.
    if os.environ.get("RASTERD_TAP") and not report.passed:
        if report.skipped:
            reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else ""
            _tap(f"ok - {report.nodeid} # SKIP {reason}")
        else:
            _tap(f"not ok - {report.nodeid} (collecting)")


_terminal = None


def pytest_sessionstart(session):
    global _terminal
    _terminal = session.config.pluginmanager.get_plugin("terminalreporter")
