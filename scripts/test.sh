#!/usr/bin/env bash
# Install everything the test suite needs, then lint, type-check, build the docs and run the
# whole suite.
#   - Python packages: into .venv, from requirements-dev.txt (pinned);
#   - Chromium for the browser tests: Debian's package (needs root or sudo), because
#     `playwright install` cannot download browsers here. Without it those tests FAIL.
#   - nginx for the deployment test (tests/test_deploy.py replays deploy/nginx/ in front of
#     two crosslink servers): Debian's package. Without it that test FAILS.
# Usage: bash scripts/test.sh [pytest arguments]
#   With no arguments: the fast lane (pytest -m "not slow", on every core) and then the slow
#   lane (real browsers, servers, thousands of fuzzed inputs: its computations on every core,
#   then its browsers, servers and signals one at a time), each printing its slowest tests,
#   and the time of every step. With arguments: pytest with them, once.
set -euo pipefail
cd "$(dirname "$0")/.."
started=$SECONDS
step() { printf '\n== %s (%d s so far)\n' "$1" "$((SECONDS - started))"; }

if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/sbin/nginx ]; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      chromium fonts-liberation nginx >/dev/null
  elif command -v sudo >/dev/null 2>&1; then
    sudo apt-get update -qq
    sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      chromium fonts-liberation nginx >/dev/null
  else
    echo "warning: /usr/bin/chromium or /usr/sbin/nginx is missing and cannot be installed" \
         "without root; the browser and deployment tests will fail" >&2
  fi
fi

step "install"
python3 -m venv .venv
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet -r requirements-dev.txt -e .
step "ruff and pyright"
.venv/bin/python -m ruff check .
.venv/bin/pyright
step "the documentation site"
# the documentation site, warnings as errors, every gallery example run (docs/examples/)
rm -rf docs/_build docs/auto_examples docs/sg_execution_times.rst
MPLBACKEND=Agg .venv/bin/sphinx-build -W --keep-going -q -b html docs docs/_build/html
if [ "$#" -gt 0 ]; then
  step "pytest $*"
  .venv/bin/python -m pytest "$@"
else
  step "the fast lane: pytest -m 'not slow' -n auto"
  .venv/bin/python -m pytest -m "not slow" -n auto --durations=15
  # the slow lane in two: its computations on every core (seeded, deterministic), then what
  # measures time or owns a server, a browser or a signal, one at a time
  serial=(tests/browser tests/test_deploy.py tests/test_lifecycle.py)
  step "the slow lane's computations: pytest -m slow -n auto (all but ${serial[*]})"
  .venv/bin/python -m pytest -m slow -n auto --durations=15 tests \
    "${serial[@]/#/--ignore=}"
  step "the slow lane's browsers, servers and signals: pytest -m slow ${serial[*]}"
  .venv/bin/python -m pytest -m slow --durations=15 "${serial[@]}"
fi
step "done"
