#!/bin/bash
# clang-tidy over the core, the port layer and the tools with the checks of
# .clang-tidy at the top of the tree (each check left out says why there),
# on this build's compile_commands.json; clean: any warning fails. Skipped
# without clang-tidy (scripts/setup.sh installs it).
set -u
src=${TL_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
build=${TL_BUILD_DIR:-$src/build}
if ! command -v clang-tidy >/dev/null 2>&1; then
    echo "SKIP: clang-tidy is not installed (apt-get install clang-tidy)"
    exit 77
fi
if [ ! -f "$build/compile_commands.json" ]; then
    echo "FAIL: $build/compile_commands.json is missing (CMAKE_EXPORT_COMPILE_COMMANDS)"
    exit 1
fi
cd "$src" || exit 1
out=$(mktemp)
trap 'rm -f "$out"' EXIT
# Only files this build compiles (port/opencv's C files on cv_opencv.cpp
# and cv_none.c are alternatives: one of them is in the build).
files=()
for f in src/*.c src/*/*.c port/*/*.c tools/*.c tools/*/*.c; do
    if grep -q "\"file\": \"[^\"]*/$f\"" "$build/compile_commands.json" ||
            grep -q "\"file\": \"$src/$f\"" "$build/compile_commands.json"; then
        files+=("$f")
    fi
done
printf '%s\n' "${files[@]}" | xargs -P 2 -n 4 clang-tidy -p "$build" --quiet >"$out" 2>&1
rc=$?
grep -E "(warning|error):" "$out"
if [ $rc -ne 0 ] || grep -q -E "(warning|error):" "$out"; then
    cat "$out" | head -n 200
    echo "FAIL: clang-tidy reported the above ($(clang-tidy --version | grep -o 'version [0-9.]*'))"
    exit 1
fi
echo "PASS: clang-tidy clean over ${#files[@]} files ($(clang-tidy --version | grep -o 'version [0-9.]*'))"
