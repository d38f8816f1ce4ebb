#!/usr/bin/env bash
# Installs the tools some tests run besides troupe's own build: Node.js
# (Debian's nodejs and npm, when there is no node) and the npm packages of
# tools/gltf-validate (the Khronos glTF Validator, at the version its
# package-lock.json pins) into tools/gltf-validate/node_modules. Only the
# tests use them; nothing is downloaded when troupe builds or runs.
# Idempotent: does nothing when both are there.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "troupe: installing Debian packages: nodejs npm"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "troupe: need root or sudo to install nodejs npm" >&2; exit 1; }
    SUDO=sudo
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
fi

validator=tools/gltf-validate
want=$(node -p "require('./$validator/package-lock.json').packages['node_modules/gltf-validator'].version")
have=$(node -p "try { require('./$validator/node_modules/gltf-validator/package.json').version } catch { '' }")
if [ "$have" != "$want" ]; then
  echo "troupe: installing the npm test tool gltf-validator $want into $validator"
  npm ci --prefix "$validator" --no-audit --no-fund --silent
fi
