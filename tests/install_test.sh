#!/usr/bin/env bash
# `cmake --install` the library into a temporary prefix and build a downstream project against it.
set -eu
build="$1"; src="$2"; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$tmp/b" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/b" >/dev/null
"$tmp/b/consumer"
echo "1 passed, 0 failed"
