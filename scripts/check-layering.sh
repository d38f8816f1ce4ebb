#!/usr/bin/env bash
# The module layering (docs/architecture.md), checked on every #include:
#   base      → (nothing of troupe's)
#   motion    → base
#   perf      → base, motion          (never crowd)
#   crowd     → base, motion          (never perf)
#   live      → base, motion          (network input and output: OSC, VMC)
#   viz       → base, motion          (never a system: perf, crowd)
#   crowd_viz → base, motion, crowd, viz
#   perf_viz  → base, motion, perf, viz (never crowd)
#   perf_live → base, motion, perf, live (never crowd)
#   gui       → base, motion, perf, crowd, live, perf_live
#   app       → anything below it
# Nothing but app includes app, and nothing but app includes gui.
# Usage: scripts/check-layering.sh [SRC_DIR]   (default: src beside this script)
# Prints every include across a forbidden edge as FILE:LINE and exits 1.
set -euo pipefail
src=${1:-"$(dirname "$0")/../src"}
[ -d "$src" ] || { echo "check-layering: $src: no such folder" >&2; exit 1; }

# MODULE: the modules it may include besides itself.
rules='base:
motion:base
perf:base motion
crowd:base motion
live:base motion
viz:base motion
crowd_viz:base motion crowd viz
perf_viz:base motion perf viz
perf_live:base motion perf live
gui:base motion perf crowd live perf_live
app:*'

modules=$(find "$src" -mindepth 1 -maxdepth 1 -type d -printf '%f\n' | sort | tr '\n' ' ')
grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"[^/"]+/' "$src" --include='*.h' --include='*.cpp' | sort -t: -k1,1 -k2,2n |
  awk -v src="$src/" -v modules="$modules" -v rules="$rules" '
    BEGIN {
      n = split(modules, m, " "); for (i = 1; i <= n; ++i) is_module[m[i]] = 1
      r = split(rules, rl, "\n")
      for (i = 1; i <= r; ++i) { split(rl[i], kv, ":"); may[kv[1]] = " " kv[2] " " }
    }
    {
      file = $0; sub(/:.*/, "", file)
      rest = substr($0, length(file) + 2); line = rest; sub(/:.*/, "", line)
      text = substr(rest, length(line) + 2)
      rel = substr(file, length(src) + 1); from = rel; sub(/\/.*/, "", from)
      to = text; sub(/^[^"]*"/, "", to); sub(/\/.*/, "", to)
      if (!(to in is_module)) next
      ++checked
      if (from == to || may[from] == " * " || index(may[from], " " to " ") > 0) next
      gsub(/[ \t]+/, " ", text)
      printf "%s:%s: %s may not include %s (%s)\n", rel, line, from, to, text
      ++bad
    }
    END {
      if (bad > 0) { print "check-layering: " bad " includes across forbidden edges (see docs/architecture.md)" > "/dev/stderr"; exit 1 }
      print "check-layering: " checked " includes between modules, all along allowed edges"
    }'
