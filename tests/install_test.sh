#!/usr/bin/env bash
# `cmake --install` the library into a temporary prefix and build a downstream project against it;
# the Python module, when built, is installed under the prefix's site-packages and imports from there.
set -eu
build="$1"; src="$2"; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$tmp/b" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/b" >/dev/null
"$tmp/b/consumer"
passed=1
module=$(find "$tmp/prefix" -name 'stridemap.cpython-*.so' | head -n 1)
if [ -f "$build/CMakeCache.txt" ] && grep -q '^STRIDEMAP_PYTHON_INSTALL_DIR' "$build/CMakeCache.txt"; then
  [ -n "$module" ] || { echo "FAIL: the Python module was not installed"; exit 1; }
  case "$module" in */dist-packages/*) ;; *) echo "FAIL: $module is not in a dist-packages folder"; exit 1 ;; esac
  (cd "$tmp" && PYTHONPATH=$(dirname "$module") /usr/bin/python3 -c "
import stridemap
a = stridemap.analyze(stridemap.Config('$src/data/compass_gait.yaml'))
assert a.stable and stridemap.__file__.startswith('$tmp/prefix'), (a, stridemap.__file__)
print('installed module:', stridemap.__file__, a)")
  passed=2
fi
echo "$passed passed, 0 failed"
