# Sourced by the script tests that render the HTML report in headless
# Chromium (not a test itself: it lives outside test/*.sh). Needs TOOL set;
# skips (77) without the tool, chromium or node. Sets SRC (the repository),
# CHROMIUM, T (a scratch folder, removed on exit) and defines fail and
# chrome OUT ARGS... (chromium with a fresh profile, its stdout to OUT and
# its stderr to OUT.err).
if [ ! -x "$TOOL" ]; then echo "SKIP: no travlearn tool at $TOOL"; exit 77; fi
CHROMIUM=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROMIUM" ]; then echo "SKIP: chromium is not installed"; exit 77; fi
if ! command -v node >/dev/null 2>&1; then echo "SKIP: node is not installed (image checks)"; exit 77; fi
SRC=${TL_SOURCE_DIR:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}
T=$(mktemp -d "${TMPDIR:-/tmp}/tl_chromium.XXXXXX")
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
chrome() {
    local out=$1; shift
    local profile; profile=$(mktemp -d "$T/profile.XXXXXX")
    timeout 180 "$CHROMIUM" --headless --no-sandbox --disable-gpu --disable-background-networking \
        --disable-component-update --disable-sync --no-first-run --hide-scrollbars \
        --user-data-dir="$profile" "$@" >"$out" 2>"$out.err"
}
