# Sourced by core_stack.sh and core_baremetal.sh (not a test itself).
# tl_core_objects DIR CC FLAGS...: compile every file of src/ into DIR the
# way the build compiles the core (C99, freestanding, its warnings as
# errors), with -fstack-usage and -fcallgraph-info=su, so DIR holds the
# objects and their .su and .ci files.
tl_core_objects() {
    local dir=$1 cc=$2 f
    shift 2
    mkdir -p "$dir"
    for f in "$src"/src/*.c "$src"/src/*/*.c; do
        (cd "$dir" && "$cc" -std=c99 -ffreestanding -Wall -Wextra -Wpedantic -Wconversion \
            -Wshadow -Werror -ffp-contract=off "$@" -fstack-usage -fcallgraph-info=su \
            -I"$src/include" -I"$src/src" -c "$f" -o "$(basename "$f" .c).o") || {
            echo "FAIL: $cc could not compile $f"
            return 1
        }
    done
}
