#!/usr/bin/env bash
# The whole test suite: ruff, mypy, pytest on the installed package, and the C++ tests under ctest.
# Run after `pip install '.[test]'`; exits non-zero if any part fails.
set -uo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build/ctest"
cd "$root"
failed=()

have_gtest() {
  [[ -n "${GTest_DIR:-}" ]] && return 0
  compgen -G "/usr/lib/cmake/GTest/GTestConfig.cmake" >/dev/null ||
    compgen -G "/usr/lib/*/cmake/GTest/GTestConfig.cmake" >/dev/null ||
    compgen -G "/usr/local/lib*/cmake/GTest/GTestConfig.cmake" >/dev/null ||
    compgen -G "/usr/local/lib/*/cmake/GTest/GTestConfig.cmake" >/dev/null
}

install_gtest() {
  if [[ $EUID -ne 0 ]] || ! command -v apt-get >/dev/null; then
    echo "run_all.sh: GoogleTest's CMake config is missing; install libgtest-dev (sudo apt-get install libgtest-dev)" >&2
    return 1
  fi
  echo "== installing libgtest-dev"
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -q libgtest-dev || { apt-get update -q && apt-get install -y -q libgtest-dev; }
}

echo "== ruff check, ruff format --check"
ruff check . || failed+=(ruff)
ruff format --check . || failed+=(ruff-format)

echo "== mypy (pyproject.toml says which packages)"
mypy || failed+=(mypy)

# The pytest script, unlike `python -m pytest`, does not put the current directory first on sys.path,
# and pytest's --import-mode=append (pyproject.toml) puts the repository root, which the tests package
# needs, last: the tests import the installed package with its compiled _kernel.
echo "== pytest"
pytest
status=$?
if [[ $status -ne 0 ]]; then
  failed+=(pytest)  # includes exit 5: a suite that collects no tests is a failure
fi

echo "== ctest"
if have_gtest || install_gtest; then
  if cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release \
      -DEI_BUILD_TESTS=ON -DEI_BUILD_PYTHON=OFF -DEI_WERROR=ON &&
    cmake --build "$build_dir" -j2; then
    ctest --test-dir "$build_dir" --output-on-failure --no-tests=error -j2 || failed+=(ctest)
  else
    failed+=(cmake-build)
  fi
else
  failed+=(gtest-missing)
fi

if [[ ${#failed[@]} -gt 0 ]]; then
  echo "run_all.sh: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "run_all.sh: all passed"
