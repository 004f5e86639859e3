#!/usr/bin/env bash
# The C++ tests and the kernel's pytest subset under AddressSanitizer and UndefinedBehaviorSanitizer.
#
# Builds the kernel, the GoogleTest executables and the _kernel module with -fsanitize=address,undefined
# (any undefined behaviour aborts: -fno-sanitize-recover), runs ctest, then runs the pytest files that drive
# the kernel hardest against that module. Python itself is not instrumented, so the ASan runtime is preloaded
# and the sanitized module is imported from a staging copy of the packages. Leak checking is off: CPython
# keeps its objects alive at exit by design. Run after `pip install '.[test]'`; exits non-zero on any report.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${EI_SANITIZER_BUILD_DIR:-$root/build/sanitizers}"
stage="$build_dir/stage"
cd "$root"

# The files that reach the kernel through every binding: contracts, fleet, geometry, reflexes, alignment,
# the reflex/respond equivalence of every method, the kernel learner against the Python one, and the golden
# run (a whole simulation). About two minutes here; the rest of the suite adds Python, not kernel paths.
pytest_files=(
  tests/kernel
  tests/methods/test_reflex_equivalence.py
  tests/methods/test_method_motion.py
  tests/learning/test_learning_kernel_backend.py
  tests/learning/test_learning_state_features.py
  tests/sim/test_sim_golden.py
)

python="$(command -v python3)"
# The module build needs pybind11 and Eigen's CMake configs, which a wheel build keeps in its own isolated
# environment; the versions are those of pyproject.toml's build requirements.
"$python" -c "import pybind11" 2>/dev/null || "$python" -m pip install -q "pybind11>=2.12"
"$python" -c "import cmeel" 2>/dev/null || "$python" -m pip install -q "cmeel-eigen>=3.4"

sanitize="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
echo "== sanitizer build ($build_dir)"
# Debug disables link-time optimisation (slow and unhelpful under ASan); -O1 keeps the tests quick.
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DCMAKE_CXX_FLAGS="$sanitize" -DCMAKE_EXE_LINKER_FLAGS="$sanitize" -DCMAKE_MODULE_LINKER_FLAGS="$sanitize" \
  -DCMAKE_SHARED_LINKER_FLAGS="$sanitize" -DEI_BUILD_TESTS=ON -DEI_BUILD_PYTHON=ON -DEI_WERROR=ON \
  -DPython_EXECUTABLE="$python" >/dev/null
cmake --build "$build_dir" -j2

# Reports go to files as well as they can: pytest captures the test process's stderr, and a process that a
# sanitizer stops has no chance to print what it captured.
reports="$build_dir/reports"
rm -rf "$reports"
mkdir -p "$reports"
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:strict_init_order=1:log_path=$reports/asan"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$reports/ubsan"
show_reports() {
  local status=$?
  if compgen -G "$reports/*" >/dev/null; then
    echo "run_sanitizers.sh: sanitizer reports:" >&2
    cat "$reports"/* >&2
    status=1
  fi
  exit "$status"
}
trap show_reports EXIT

echo "== ctest under ASan+UBSan"
ctest --test-dir "$build_dir" --output-on-failure --no-tests=error -j2

echo "== kernel pytest subset under ASan+UBSan"
module="$(find "$build_dir/cpp" -maxdepth 1 -name '_kernel*.so' | head -n 1)"
[[ -n "$module" ]] || { echo "run_sanitizers.sh: no _kernel module in $build_dir/cpp" >&2; exit 1; }
rm -rf "$stage"
mkdir -p "$stage"
cp -r ei_framework plugins/ei_plugins conf tests pyproject.toml "$stage/"
find "$stage" -name '_kernel*.so' -delete
cp "$module" "$stage/ei_framework/"
# libstdc++ is preloaded with the ASan runtime: Python is not linked against it, and ASan's interceptor of
# C++ throws must find the real one when it starts.
preload="$(c++ -print-file-name=libasan.so) $(c++ -print-file-name=libstdc++.so)"
cd "$stage"
# Python from the staging folder, which -c puts first on sys.path. An editable install's import hook would
# still redirect ei_framework to the source tree and its unsanitized module, so it is taken out first.
sanitized_python() {
  LD_PRELOAD="$preload" PYTHONMALLOC=malloc "$python" -c '
import sys
sys.meta_path[:] = [f for f in sys.meta_path if not type(f).__name__.startswith("ScikitBuild")]
from pathlib import Path
from ei_framework import _kernel
if Path.cwd().resolve() not in Path(_kernel.__file__).resolve().parents:
    raise SystemExit(f"run_sanitizers.sh: imported {_kernel.__file__}, not the sanitized module")
import pytest
sys.exit(pytest.main(sys.argv[1:]))
' "$@"
}
sanitized_python -q -p no:cacheprovider "${pytest_files[@]}"
echo "run_sanitizers.sh: clean"
