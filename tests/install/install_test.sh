#!/usr/bin/env bash
# Installs the build into a fresh prefix, then configures, builds and runs examples/cmake (a
# project of its own that does find_package(ftquad) and links ftq::core, ftq::tuning, ftq::verify)
# against that prefix alone. Usage: install_test.sh CMAKE BUILD_DIR CONSUMER_SRC WORK_DIR
set -euo pipefail
cmake_cmd=$1 build=$2 consumer=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
"$cmake_cmd" --install "$build" --prefix "$work/prefix" >"$work/install.log"
test -f "$work/prefix/lib/cmake/ftquad/ftquadConfig.cmake"
test -f "$work/prefix/include/ftq/simulate.h"
# Only the install prefix: the source tree's include folders must not be needed.
"$cmake_cmd" -S "$consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log"
if grep -rq "$(cd "$consumer/../.." && pwd)/core/include" "$work/consumer/CMakeFiles" 2>/dev/null; then
  echo "the consumer build points into the ftquad source tree" >&2
  exit 1
fi
"$cmake_cmd" --build "$work/consumer" -j2 >"$work/build.log"
"$work/consumer/gain_check" | tee "$work/run.log"
grep -q '"T_max"' "$work/run.log"
grep -q '^table 1: ok' "$work/run.log"
