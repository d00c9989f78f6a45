"""Under CI=true (`.ci/run`), a skip is a failure.

`make test` installs every dependency the tests use (the core, the LAMMPS
wheel and plugin, gsd, freud, scipy, g++), so a test that skips in CI hides a
broken install or a broken code path.  Outside CI the skips stay, with their
reasons, for partial set-ups."""

import os

import pytest

STRICT = os.environ.get("CI", "").lower() == "true"


def _fail_skip(report, what):
    if STRICT and report.skipped:
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        report.outcome = "failed"
        report.longrepr = f"CI=true: {what} is a failure ({reason})"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    _fail_skip(outcome.get_result(), "a skip")


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    outcome = yield
    _fail_skip(outcome.get_result(), "a module-level skip")
