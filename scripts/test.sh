#!/usr/bin/env bash
# Install everything the test suite needs into .venv, then lint and run the whole suite.
# Usage: bash scripts/test.sh [pytest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet -r requirements-dev.txt -e .
.venv/bin/python -m ruff check .
.venv/bin/python -m pytest "$@"
