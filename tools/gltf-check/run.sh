#!/usr/bin/env bash
# Opens a crowd glTF export in Blender and in three.js and checks both
# against the scene: a skinned body per character, root joints on their
# path points, hidden outside their frames, and the viewers' framing box
# equal to the scene's extent (see the two scripts). Not part of the test
# suite: it installs Blender (Debian `blender`, `python3-numpy`) and
# three.js (npm `three`, into a temporary folder), which the tests do not
# need.
#   tools/gltf-check/run.sh CROWD.glb SCENE.json
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 CROWD.glb SCENE.json" >&2; exit 2; }
here="$(cd "$(dirname "$0")" && pwd)"
glb="$(realpath "$1")" scene="$(realpath "$2")"
need=()
command -v blender >/dev/null || need+=(blender python3-numpy)
command -v npm >/dev/null || need+=(npm)
if [ ${#need[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${need[@]}"
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$here/three_check.mjs" "$work/"
(cd "$work" && npm init -y >/dev/null && npm install --silent three >/dev/null)
status=0
(cd "$work" && node three_check.mjs "$glb" "$scene") || status=1
blender -b --python-exit-code 1 --python "$here/blender_check.py" -- "$glb" "$scene" >"$work/blender.log" 2>&1 || status=1
grep -E "^Blender [0-9.]+: |Error" "$work/blender.log" || { tail -20 "$work/blender.log"; status=1; }
exit $status
