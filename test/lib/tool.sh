# Sourced by the script tests that drive the travlearn tool (not a test
# itself: it lives outside test/*.sh). Sets src (the repository), tool,
# tmp (removed on exit) and run (the tool, under TL_EMULATOR for a cross
# build); skips (77) when the tool is not built.
src=${TL_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}
tool=${TL_TOOL:-}
if [ -z "$tool" ] || [ ! -x "$tool" ]; then
    echo "SKIP: the travlearn tool is not built (TL_TOOL unset)"
    exit 77
fi
# A cross build runs the tool under its emulator (e.g. qemu-aarch64 -L ...).
run() { ${TL_EMULATOR:-} "$tool" "$@"; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
golden_log=$src/test/golden/scenario8.mcap

# Skip when this build's capacities differ from the golden log's.
skip_unless_golden_capacities() {
    if run info "$golden_log" | grep -q "DIFFER from this build"; then
        echo "SKIP: this build's capacities differ from the golden log's"
        exit 77
    fi
}

# Checks that count and go on (a script reports $fails at its end):
# fail TEXT counts one; expect CODE GOT FILE TEXT...: the exit code GOT of
# the last command is CODE and its output FILE holds every TEXT.
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
expect() {
    local want=$1 got=$2 out=$3
    shift 3
    [ "$got" -eq "$want" ] || fail "exit $got, wanted $want: $(head -c 600 "$out")"
    for t in "$@"; do
        grep -qF -- "$t" "$out" || fail "output lacks '$t': $(head -c 600 "$out")"
    done
}
