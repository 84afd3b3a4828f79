#!/usr/bin/env bash
# Every test of the repository: the Rust workspace's (unit, integration, property, doc
# tests), then the Python package's (pytest, against numpy and scipy) on the package built
# and installed from crates/graspforce-py. Needs the Rust toolchain, CPython >= 3.11 and
# pip; maturin, numpy, scipy, pytest and dask[distributed] (for the LocalCluster test) are
# installed with pip where missing, in a virtual environment under target/ (made once,
# then reused).
#
#   PYTHON=python3.11 scripts/test-all.sh    # another interpreter (default: python3)
#   scripts/test-all.sh -k threads           # arguments go to pytest
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace

python="${PYTHON:-python3}"
venv=target/py-venv
if [ -x "$venv/bin/python" ] || "$python" -m venv "$venv"; then
  py="$venv/bin/python"
  user=()
else
  # No venv module (some distributions package it apart): the user's site-packages.
  echo "note: '$python -m venv' failed; installing with pip --user instead" >&2
  py="$python"
  user=(--user)
fi

missing=()
for need in maturin:maturin pytest:pytest numpy:numpy scipy:scipy "distributed:dask[distributed]"; do
  module="${need%%:*}" package="${need#*:}"
  "$py" -c "import $module" 2>/dev/null || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  "$py" -m pip install --quiet "${user[@]}" "${missing[@]}"
fi

# The package as a user installs it (a wheel built by maturin, the build backend of its
# pyproject.toml), with the maturin installed above, and rebuilt every time.
"$py" -m pip install --quiet "${user[@]}" --no-build-isolation --force-reinstall --no-deps \
  ./crates/graspforce-py

"$py" -m pytest crates/graspforce-py/tests -q "$@"
