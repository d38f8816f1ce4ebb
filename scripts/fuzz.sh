#!/usr/bin/env bash
# Fuzzes troupe's readers with libFuzzer under AddressSanitizer and
# UndefinedBehaviorSanitizer (preset "fuzz", targets in fuzz/).
#
#   scripts/fuzz.sh TARGET SECONDS   run one target (bvh, scene, edit_ops, ui_script, view_script, sensor_csv,
#                                    sensor_layout, database, trajectory, osc, live_maps) for SECONDS on a working copy of its
#                                    corpus in build/fuzz/corpus/TARGET (new inputs land there; crashes in
#                                    build/fuzz/findings/TARGET)
#   scripts/fuzz.sh --replay         run every committed corpus and regression file once (for CI); fails on
#                                    any crash, leak, sanitizer report or timeout
#   scripts/fuzz.sh --smoke SECONDS  fuzz every target for SECONDS each on a scratch copy of its corpus (for
#                                    CI); fails on the first finding and keeps it in build/fuzz/findings/TARGET
#   scripts/fuzz.sh --list           the targets
#
# Every input must end in success or a troupe::base::Error; anything else is
# a finding. A finding is fixed in the reader, and its input committed as
# fuzz/regressions/TARGET/NAME so --replay keeps it fixed.
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD="$ROOT/build/fuzz"
TARGETS=(bvh scene edit_ops ui_script view_script sensor_csv sensor_layout database trajectory osc live_maps)
# Longest input per target: the readers' work grows with the input, the bugs do not need big files.
declare -A MAX_LEN=([bvh]=16384 [scene]=8192 [edit_ops]=4096 [ui_script]=4096 [view_script]=2048 [sensor_csv]=8192
                    [sensor_layout]=2048 [database]=65536 [trajectory]=8192 [osc]=4096 [live_maps]=4096)
COMMON=(-rss_limit_mb=2048 -timeout=10)
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

usage() { sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }

# One build at a time: fuzzers started side by side share the build folder.
build() {
  mkdir -p "$BUILD"
  flock "$BUILD/.build-lock" "$ROOT/scripts/build.sh" fuzz "$@"
}

# Extra seeds read in place from the shared data folder (never copied into the repository).
extra_seeds() {
  local data="${TROUPE_DATA:-$ROOT/../shared/data}"
  case "$1" in
    bvh) ls -S -r "$data"/mocap/bandai1/*.bvh 2>/dev/null | head -3 || true ;;  # the three smallest clips
    trajectory) ls "$data"/crowd/*/*/obsmat.txt "$data"/crowd/*/*/groups.txt "$data"/crowd/*/*/H.txt 2>/dev/null || true ;;
  esac
}

[ $# -ge 1 ] || usage
case "$1" in
  --list) printf '%s\n' "${TARGETS[@]}"; exit 0 ;;
  --replay)
    build "${TARGETS[@]/#/fuzz_}"
    start=$(date +%s)
    for t in "${TARGETS[@]}"; do
      files=()
      for d in "$ROOT/fuzz/corpus/$t" "$ROOT/fuzz/regressions/$t"; do
        [ -d "$d" ] && while IFS= read -r f; do files+=("$f"); done < <(find "$d" -type f | sort)
      done
      [ ${#files[@]} -gt 0 ] || continue
      echo "fuzz replay: $t (${#files[@]} inputs)"
      "$BUILD/fuzz/fuzz_$t" "${COMMON[@]}" -runs=0 "${files[@]}" >"$BUILD/replay-$t.log" 2>&1 ||
        { tail -40 "$BUILD/replay-$t.log"; echo "fuzz replay: $t FAILED (log: $BUILD/replay-$t.log)" >&2; exit 1; }
    done
    echo "fuzz replay: all targets clean in $(($(date +%s) - start)) s"
    exit 0 ;;
  --smoke)
    [ $# -eq 2 ] && [[ "$2" =~ ^[0-9]+$ ]] || usage
    build "${TARGETS[@]/#/fuzz_}"
    for t in "${TARGETS[@]}"; do
      work=$(mktemp -d)
      findings="$BUILD/findings/$t"
      mkdir -p "$findings"
      cp "$ROOT/fuzz/corpus/$t"/* "$work"/ 2>/dev/null || true
      dict=()
      [ -f "$ROOT/fuzz/$t.dict" ] && dict=(-dict="$ROOT/fuzz/$t.dict")
      log="$BUILD/smoke-$t.log"
      if ! (cd "$findings" && "$BUILD/fuzz/fuzz_$t" "${COMMON[@]}" "${dict[@]}" -max_len="${MAX_LEN[$t]}" \
              -max_total_time="$2" -print_final_stats=1 -artifact_prefix="$findings/" "$work") >"$log" 2>&1; then
        tail -40 "$log"
        rm -rf "$work"
        echo "fuzz smoke: $t FOUND A PROBLEM (input in $findings, log: $log)" >&2
        exit 1
      fi
      rm -rf "$work"
      runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
      cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
      echo "fuzz smoke: $t clean, ${runs:-?} inputs in $2 s, ${cov:-cov: ?}"
    done
    exit 0 ;;
  -h|--help) usage ;;
esac

[ $# -eq 2 ] || usage
target=$1 seconds=$2
[[ " ${TARGETS[*]} " == *" $target "* ]] || { echo "fuzz: unknown target '$target' (scripts/fuzz.sh --list)" >&2; exit 2; }
build "fuzz_$target"
work="$BUILD/corpus/$target"
findings="$BUILD/findings/$target"
mkdir -p "$work" "$findings"
cp -n "$ROOT/fuzz/corpus/$target"/* "$work"/ 2>/dev/null || true
seeds="$BUILD/seeds/$target"  # real files as extra seeds, copied into the build folder only
mkdir -p "$seeds"
while IFS= read -r f; do
  [ -n "$f" ] && cp "$f" "$seeds/$(echo "$f" | tr '/' '_')"
done < <(extra_seeds "$target")
dict=()
[ -f "$ROOT/fuzz/$target.dict" ] && dict=(-dict="$ROOT/fuzz/$target.dict")
cd "$findings"
exec "$BUILD/fuzz/fuzz_$target" "${COMMON[@]}" "${dict[@]}" -max_len="${MAX_LEN[$target]}" -max_total_time="$seconds" \
  -print_final_stats=1 -artifact_prefix="$findings/" "$work" "$seeds"
