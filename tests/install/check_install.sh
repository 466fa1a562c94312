#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds a consumer project
# against it with find_package(evtrack).
set -euo pipefail
BUILD="$1"; SRC="$2"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
cmake --install "$BUILD" --prefix "$TMP/prefix" > "$TMP/install.log"
# The consumer uses the build tree's compiler (and its sanitizers, if any).
CXX="$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$BUILD/CMakeCache.txt")"
extra=()
if grep -q '^EVTRACK_SANITIZE:BOOL=ON' "$BUILD/CMakeCache.txt" || grep -q '^EVTRACK_FUZZ:BOOL=ON' "$BUILD/CMakeCache.txt"; then
  extra+=(-DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
fi
cmake -S "$SRC/tests/install/consumer" -B "$TMP/consumer" -DCMAKE_PREFIX_PATH="$TMP/prefix" \
      ${CXX:+-DCMAKE_CXX_COMPILER="$CXX"} "${extra[@]}" > "$TMP/configure.log"
cmake --build "$TMP/consumer" > "$TMP/build.log"
"$TMP/consumer/consumer"
