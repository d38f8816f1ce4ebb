#!/usr/bin/env bash
# The main job on the default data: installs what is missing, builds the
# release preset, checks the whole data folder, summarises a clip, converts
# it (exact round trip, then sliced + mirrored + 60 fps), builds a motion
# database, reconstructs a held-out clip from five synthetic sensors, replays
# them as a live session, evaluates every method on the held-out split with a
# report folder, and says where the results went.
# Data folder: $TROUPE_DATA, else ../shared/data beside the project.
# Output folder: $TROUPE_OUT, else out/demo in the project.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release troupe

troupe=build/release/src/app/troupe
out=${TROUPE_OUT:-out/demo}
mkdir -p "$out"
data_args=()
[ -n "${TROUPE_DATA:-}" ] && data_args=(--data "$TROUPE_DATA")
data=${TROUPE_DATA:-../shared/data}
clip="$data/mocap/bandai1/dataset-1_walk_normal_001.bvh"
if [ ! -f "$clip" ]; then
  echo "troupe: demo clip not found: $clip (set TROUPE_DATA to a folder with mocap/bandai1/)" >&2
  exit 1
fi

echo
echo "== troupe data check (every BVH and trajectory file, with BVH round trips)"
"$troupe" data check --round-trip "${data_args[@]}"

echo
echo "== troupe info $clip"
"$troupe" info "$clip"

echo
echo "== troupe convert: exact round trip"
"$troupe" convert "$clip" "$out/walk_roundtrip.bvh" --verify

echo
echo "== troupe convert: frames 30-120, mirrored, resampled to 60 fps"
"$troupe" convert "$clip" "$out/walk_mirrored_60fps.bvh" --from 30 --to 120 --mirror --fps 60 --verify

echo
echo "== troupe perf build-db: motion database of every clip but the held-out split"
"$troupe" perf build-db "${data_args[@]}" --out "$out/perf.db"

heldout="$data/mocap/bandai1/dataset-1_walk_proud_001.bvh"
echo
echo "== troupe perf reconstruct: a held-out clip from five synthetic sensors (kcca, filter, IK)"
"$troupe" perf reconstruct --db "$out/perf.db" --from-bvh "$heldout" --out "$out/walk_proud_kcca.bvh"

echo
echo "== troupe perf run: the same sensors as a live session, paced at the capture rate"
"$troupe" perf run --db "$out/perf.db" --sensors "$out/walk_proud_kcca.sensors.csv" --realtime

echo
echo "== troupe perf eval: every method on the held-out split, with a report folder"
"$troupe" perf eval "${data_args[@]}" --db "$out/perf.db" --report "$out/perf-report"

crowd_src="$data/crowd/ucy/students03/obsmat.txt"
echo
echo "== troupe crowd import: students03 (UCY) with its groups as interactions and varied clips matched to speed"
"$troupe" crowd import "$crowd_src" "${data_args[@]}" --out "$out/students03.json"

echo
echo "== troupe crowd edit: a cage around the south-west crowd, pinned, dragged; collisions resolved"
"$troupe" crowd edit "$out/students03.json" --ops examples/crowd/students03-edit.json \
  --out "$out/students03-edited.json" --history "$out/students03-history.json"

echo
echo "== troupe crowd export: three characters as full-body BVH and glTF, their paths as CSV"
"$troupe" crowd export "$out/students03-edited.json" "${data_args[@]}" --characters 1,2,3 \
  --bvh "$out/students03-bvh" --gltf "$out/students03.glb" --csv "$out/students03-paths.csv"

echo
echo "== troupe crowd render: before and after"
"$troupe" crowd render "$out/students03.json" --out "$out/students03-before.png"
"$troupe" crowd render "$out/students03-edited.json" --before "$out/students03.json" --cages \
  --out "$out/students03-after.png"

echo
echo "Crowd edit: $out/students03-edited.json (history $out/students03-history.json); pictures" \
  "$out/students03-before.png and $out/students03-after.png; full body $out/students03.glb and $out/students03-bvh/"
echo "Reconstruction: $out/walk_proud_kcca.bvh (sensors: $out/walk_proud_kcca.sensors.csv)"
echo "Evaluation report: $out/perf-report/report.md"
echo "Results are in $out/:"
ls -l "$out"
