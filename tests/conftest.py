"""Shared fixtures: the paper's study, run once per test session."""

import pytest

import crosslink


@pytest.fixture(scope="session")
def paper_study() -> crosslink.StudyResult:
    """The paper's six sections in its four cases, with crosslink's defaults."""
    return crosslink.run_study()


@pytest.fixture(scope="session", autouse=True)
def _stop_the_workers():
    """Stop the dashboard's worker processes (started by the page tests) before exit."""
    yield
    from dashboard import workers

    workers.shutdown()


#: Test files whose every test is slow: real browsers and servers, nginx in front of two,
#: every page over random settings (the fast lane has each page's smoke test).
SLOW_FILES = ("tests/browser/", "tests/test_deploy.py", "tests/test_pages_fuzz.py")


def pytest_collection_modifyitems(config, items):
    """Mark the real-browser and deployment tests ``slow`` (the fast lane leaves them out)."""
    for item in items:
        path = item.nodeid.split("::", 1)[0]
        if path.startswith(SLOW_FILES):
            item.add_marker(pytest.mark.slow)


@pytest.fixture
def one_slot(monkeypatch):
    """One long-run slot for the dashboard's jobs (:mod:`dashboard.jobs`), stopped after."""
    from dashboard import jobs

    monkeypatch.setenv(jobs.JOBS_ENV, "1")
    yield
    jobs.stop_all()
