#!/usr/bin/env bash
# Configures and builds one CMake preset (default: release), quietly unless
# something fails. Usage: scripts/build.sh [PRESET] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
shift || true
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! cmake --preset "$preset" >"$log" 2>&1; then cat "$log" >&2; exit 1; fi
targets=()
for t in "$@"; do targets+=(--target "$t"); done
echo "troupe: building preset '$preset'..."
if ! cmake --build --preset "$preset" -j "$(nproc)" "${targets[@]}" >"$log" 2>&1; then
  grep -E "error|FAILED" -A3 "$log" | head -80 >&2 || cat "$log" >&2
  exit 1
fi
