#!/usr/bin/env bash
# Fuzz every parser and decoder for a bounded time:
#   ./scripts/fuzz.sh [SECONDS]        (default 60 per target)
#   TL_FUZZ_TARGETS="nmea config" ./scripts/fuzz.sh 30   (only those)
# 1. Configures build-fuzz/ with clang, AddressSanitizer, UndefinedBehavior-
#    Sanitizer and TL_FUZZ=ON (every library instrumented for coverage) and
#    builds the libFuzzer binary of every test/fuzz/fuzz_<name>.c.
# 2. Runs each one for SECONDS on a scratch copy of its committed corpus
#    (test/fuzz/corpus_<name>/, which stays as committed: new coverage is
#    not committed automatically) with a memory limit, so an allocation a
#    small input should never cause is a finding too.
# 3. A finding (crash, sanitizer report, leak, timeout, out of memory) is
#    copied into the target's corpus folder as corpus_<name>/regress-<sha1>:
#    the script names the file to commit. Once committed, ctest replays it
#    in every build (test fuzz_<name>, via fuzz_main.c) and so fails until
#    the bug is fixed.
# Exits 0 when no target found anything, 1 otherwise (or when it cannot
# build); the last line reads "fuzz: N passed, M failed".
# Needs clang (scripts/setup.sh installs it). scripts/test.sh runs this
# with a short budget (TL_FUZZ_SECONDS, default 10) so CI fuzzes too.
set -uo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
case $seconds in
    '' | *[!0-9]*) echo "usage: scripts/fuzz.sh [SECONDS]" >&2; exit 2 ;;
esac
build=${TL_FUZZ_BUILD:-$root/build-fuzz}
jobs=$(nproc 2>/dev/null || echo 2)

if ! command -v clang >/dev/null 2>&1; then
    echo "fuzz: clang is not installed (scripts/setup.sh installs it)" >&2
    exit 1
fi

echo "== fuzz: building libFuzzer binaries in $build"
mkdir -p "$build"
log=$build/fuzz-build.log
if [ ! -f "$build/CMakeCache.txt" ]; then
    # OpenCV is left out: no parser needs it, and it halves the build.
    if ! CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
            -DTL_SANITIZE=ON -DTL_FUZZ=ON -DTL_WITH_OPENCV=OFF -DBUILD_TESTING=ON >"$log" 2>&1; then
        cat "$log" >&2
        echo "fuzz: configuring $build failed" >&2
        exit 1
    fi
fi
targets=()
for src in "$root"/test/fuzz/fuzz_*.c; do
    name=$(basename "$src" .c)
    name=${name#fuzz_}
    [ "$name" = main ] && continue
    if [ -n "${TL_FUZZ_TARGETS:-}" ] && ! [[ " $TL_FUZZ_TARGETS " == *" $name "* ]]; then
        continue
    fi
    targets+=("$name")
done
if [ ${#targets[@]} -eq 0 ]; then
    echo "fuzz: no targets" >&2
    exit 1
fi
build_targets=()
for t in "${targets[@]}"; do build_targets+=("fuzz_${t}_libfuzzer"); done
if ! cmake --build "$build" --parallel "$jobs" --target "${build_targets[@]}" >"$log" 2>&1; then
    tail -n 40 "$log" >&2
    echo "fuzz: building the fuzz targets failed" >&2
    exit 1
fi

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
passed=0
failed=0
for t in "${targets[@]}"; do
    bin="$build/test/fuzz_${t}_libfuzzer"
    corpus=$root/test/fuzz/corpus_$t
    work=$(mktemp -d)
    mkdir -p "$work/corpus" "$work/artifacts"
    [ -d "$corpus" ] && cp "$corpus"/* "$work/corpus/" 2>/dev/null
    echo "== fuzz: $t for ${seconds}s"
    # -rss_limit_mb / -malloc_limit_mb: a single input may not need more
    # than 1 GiB (the readers' caps keep them far below it).
    (cd "$work" && "$bin" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
        -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 \
        -artifact_prefix="$work/artifacts/" "$work/corpus" >"$work/log" 2>&1)
    rc=$?
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$' | tail -n 1)
    found=$(find "$work/artifacts" -type f | head -n 1)
    if [ $rc -eq 0 ] && [ -z "$found" ]; then
        echo "fuzz: $t: ${runs:-?} inputs, no finding"
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        tail -n 60 "$work/log"
        if [ -n "$found" ]; then
            sum=$(sha1sum "$found" | cut -c1-40)
            mkdir -p "$corpus"
            cp "$found" "$corpus/regress-$sum"
            echo "fuzz: $t: FINDING ($(basename "$found")), saved as" \
                "test/fuzz/corpus_$t/regress-$sum: fix the bug, then commit that file" \
                "(ctest's fuzz_$t replays it)"
        else
            echo "fuzz: $t: the fuzzer exited $rc without an input to keep (see above)"
        fi
    fi
    rm -rf "$work"
done
echo "fuzz: $passed passed, $failed failed"
[ $failed -eq 0 ]
