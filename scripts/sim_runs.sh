# Sourced by the scripts that score simulator runs (barrier_runs.sh,
# posts_singletons.sh). The caller sets name (for messages), help_lines
# (the sed range of its own header to print for --help) and the defaults
# frames, size and points; this parses
#   [--build DIR] [--out DIR] [--frames N] [--size WxH] [--gt-points N] [--check]
# and sets root, tool, out (a temporary folder unless given) and check, and
# defines run (the tool, under $TL_EMULATOR when set) and chance_row.
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build
out=
check=0
while [ $# -gt 0 ]; do
    case $1 in
        --build) build=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --size) size=$2; shift 2 ;;
        --gt-points) points=$2; shift 2 ;;
        --check) check=1; shift ;;
        -h|--help) sed -n "${help_lines}p" "$0"; exit 0 ;;
        *) echo "$name: unknown option $1" >&2; exit 2 ;;
    esac
done
tool=${TL_TOOL:-$build/travlearn}
[ -x "$tool" ] || { echo "$name: no $tool (build first, or --build DIR)" >&2; exit 2; }
[ -n "$out" ] || out=$(mktemp -d "${TMPDIR:-/tmp}/tl_${name%.sh}.XXXXXX")
mkdir -p "$out"
# shellcheck disable=SC2086
run() { ${TL_EMULATOR:-} "$tool" "$@"; }

# chance_row EVAL_OUTPUT NAME [WIDTH]: the per-log row of eval's "Against
# chance" table as NAME usable %correct majority %baseline above O-recall.
chance_row() {
    awk -v n="$2" -v wd="${3:-22}" '/^Against chance/ {on = 1; next}
        on && /^log / {getline; printf "%-*s %7s %9s %8s %10s %8s %8s\n", wd, n, $2, $3, $4, $5, $6, $9; exit}' \
        "$1"
}
