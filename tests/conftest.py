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
