"""Shared test configuration: hypothesis profiles, the opt-in slow group, and the shipped engine
built before the first test of each process (the suite runs on several workers, pytest-xdist)."""

import os

import pytest
from hypothesis import HealthCheck, settings

# Derandomised and deadline-free in CI (reproducible, no flaky timing); more
# examples in `thorough` for local runs: HYPOTHESIS_PROFILE=thorough pytest.
settings.register_profile(
    "ci", derandomize=True, deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("thorough", deadline=None, max_examples=500, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))


def pytest_addoption(parser):
    parser.addoption(
        "--run-slow", action="store_true", default=False, help="run the slow, opt-in checks (marked `slow`)"
    )


def pytest_collection_modifyitems(config, items):
    if config.getoption("--run-slow"):
        return
    skip = pytest.mark.skip(reason="slow check: run with --run-slow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def test_size():
    """'full' by default; CI runs the slow group with ROCKING_TEST_SIZE=small to keep it short."""
    return os.environ.get("ROCKING_TEST_SIZE", "full")


@pytest.fixture(scope="session", autouse=True)
def shipped_engine():
    """The shipped engine, built (or found in the cache) before any test of this process runs, so
    that the first build's message is in no test's captured output: tests run on several workers
    in an order that changes from run to run."""
    from rocking._engine import build

    build.load()
