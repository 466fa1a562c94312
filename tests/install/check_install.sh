#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds a consumer project
# against it with find_package(evtrack).
set -euo pipefail
BUILD="$1"; SRC="$2"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
cmake --install "$BUILD" --prefix "$TMP/prefix" > "$TMP/install.log"
cmake -S "$SRC/tests/install/consumer" -B "$TMP/consumer" -DCMAKE_PREFIX_PATH="$TMP/prefix" > "$TMP/configure.log"
cmake --build "$TMP/consumer" > "$TMP/build.log"
"$TMP/consumer/consumer"
