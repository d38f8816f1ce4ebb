#!/usr/bin/env bash
# The test command: installs what is missing (Debian packages, and the npm
# test tools: the glTF validator), builds with warnings as errors,
# runs every test (unit + integration on ../shared/data), then builds with
# AddressSanitizer + UndefinedBehaviorSanitizer and runs the unit tests, then
# fuzzes every reader for 20 s (libFuzzer, scripts/fuzz.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/check-layering.sh
scripts/install-deps.sh
scripts/install-test-tools.sh
export TROUPE_REQUIRE_GLTF_VALIDATOR=1  # installed above: the validator test must run, not skip

scripts/build.sh ci-release
echo "troupe: running all tests (release)"
ctest --preset ci-release -j "$(nproc)"

scripts/build.sh ci-asan troupe_unit_tests  # what the unit tests need, no more
echo "troupe: running unit tests under ASan + UBSan"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset ci-asan -j "$(nproc)"

echo "troupe: fuzzing every reader for 20 s (libFuzzer, ASan + UBSan)"
scripts/fuzz.sh --smoke 20
