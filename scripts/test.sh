#!/usr/bin/env bash
# Run all tests:
#   ./scripts/test.sh
# 1. build/ (configured as scripts/setup.sh does, if it is not yet): build,
#    then every ctest test (unit, scripts, determinism matrix, cross under
#    qemu, freestanding object checks, install consumer).
# 2. build-asan/ (AddressSanitizer + UndefinedBehaviorSanitizer, warnings as
#    errors): build, then ctest without the labels matrix|cross|install|static
#    (those build their own trees without sanitizers, or analyse the same code).
# 3. scripts/fuzz.sh: every fuzz target under libFuzzer (clang, ASan, UBSan)
#    for TL_FUZZ_SECONDS each (default 10; TL_TEST_FUZZ=0 skips it); each
#    target counts as one test, a finding as a failure.
# Exits non-zero if any build or test fails; the last line reads
#   tests: N passed, M failed
set -uo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root" || exit 1
jobs=$(nproc 2>/dev/null || echo 2)

passed=0
failed=0
skipped=0

# count <junit file>: add one ctest run's results to the totals.
count() {
    local line tests failures skip disabled
    # ctest writes the <testsuite ...> attributes one per line: flatten first.
    line=$(tr '\n\t' '  ' < "$1" 2>/dev/null | grep -o '<testsuite [^>]*>' | head -n 1)
    if [ -z "$line" ]; then
        echo "test.sh: no results in $1" >&2
        failed=$((failed + 1))
        return
    fi
    attr() { printf '%s\n' "$line" | sed -n "s/.* $1=\"\([0-9]*\)\".*/\1/p"; }
    tests=$(attr tests); failures=$(attr failures); skip=$(attr skipped); disabled=$(attr disabled)
    tests=${tests:-0}; failures=${failures:-0}; skip=${skip:-0}; disabled=${disabled:-0}
    # Why each skipped test did not run (ctest prints no output for skips).
    awk '
        /<testcase / {
            name = $0; sub(/.*<testcase name="/, "", name); sub(/".*/, "", name)
            notrun = ($0 ~ /status="notrun"/); first = ""; why = ""; next
        }
        notrun {
            text = $0; sub(/^[ \t]*(<system-out>)?/, "", text); sub(/<\/system-out>.*/, "", text)
            if (text ~ /^<(skipped|\/testcase)/) text = ""
            if (text != "" && first == "") first = text
            if (text != "" && why == "" && text ~ /SKIP/) why = text
        }
        /<\/testcase>/ && notrun {
            printf "  skipped %s: %s\n", name, (why != "" ? why : first); notrun = 0
        }' "$1"
    passed=$((passed + tests - failures - skip - disabled))
    failed=$((failed + failures))
    skipped=$((skipped + skip + disabled))
}

# run_tree <build dir> <what> [<configure args>...] -- [<ctest args>...]
run_tree() {
    local dir=$1 what=$2
    shift 2
    local configure=() ctest_args=()
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do configure+=("$1"); shift; done
    [ $# -gt 0 ] && shift
    ctest_args=("$@")

    echo "== $what: $dir"
    if [ ! -f "$dir/CMakeCache.txt" ] || [ ${#configure[@]} -gt 0 ]; then
        if ! cmake -S "$root" -B "$dir" "${configure[@]}"; then
            echo "test.sh: configuring $dir failed" >&2
            failed=$((failed + 1))
            return
        fi
    fi
    if ! cmake --build "$dir" --parallel "$jobs"; then
        echo "test.sh: building $dir failed" >&2
        failed=$((failed + 1))
        return
    fi
    local junit=$dir/ctest-results.xml
    rm -f "$junit"
    ctest --test-dir "$dir" --output-on-failure --parallel "$jobs" \
        --output-junit "$junit" "${ctest_args[@]}"
    count "$junit"
}

if [ -f build/CMakeCache.txt ]; then
    run_tree "$root/build" "tests" --
else
    run_tree "$root/build" "tests" \
        -DCMAKE_BUILD_TYPE=Release -DTL_WERROR=ON -DBUILD_TESTING=ON --
fi

if [ "${TL_TEST_ASAN:-1}" != 0 ]; then
    run_tree "$root/build-asan" "tests under ASan+UBSan" \
        -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTL_SANITIZE=ON -DTL_WERROR=ON -DBUILD_TESTING=ON \
        -- --label-exclude 'matrix|cross|install|static'
else
    echo "== ASan+UBSan run skipped (TL_TEST_ASAN=0)"
fi

if [ "${TL_TEST_FUZZ:-1}" != 0 ]; then
    echo "== fuzzing every target for ${TL_FUZZ_SECONDS:-10} s"
    fuzz_out=$(mktemp)
    "$root/scripts/fuzz.sh" "${TL_FUZZ_SECONDS:-10}" 2>&1 | tee "$fuzz_out"
    fuzz_line=$(grep -E '^fuzz: [0-9]+ passed, [0-9]+ failed$' "$fuzz_out" | tail -n 1)
    if [ -n "$fuzz_line" ]; then
        fp=$(printf '%s\n' "$fuzz_line" | sed 's/^fuzz: \([0-9]*\) passed.*/\1/')
        ff=$(printf '%s\n' "$fuzz_line" | sed 's/.* \([0-9]*\) failed$/\1/')
        passed=$((passed + fp))
        failed=$((failed + ff))
    else
        echo "test.sh: scripts/fuzz.sh did not run its targets" >&2
        failed=$((failed + 1))
    fi
    rm -f "$fuzz_out"
else
    echo "== fuzzing skipped (TL_TEST_FUZZ=0)"
fi

if [ $skipped -gt 0 ]; then
    echo "($skipped test(s) skipped; the reasons are listed after each ctest run)"
fi
echo "tests: $passed passed, $failed failed"
[ $failed -eq 0 ]
