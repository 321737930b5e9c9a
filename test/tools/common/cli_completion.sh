#!/bin/bash
# The generated bash completion works in bash (commands, options, option
# values, --opt=value), the generated man page renders without a troff
# warning, and both are installed.
set -u
. "$(dirname "$0")/../../lib/tool.sh"
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
bld=${TL_BUILD_DIR:?}
[ -s "$bld/travlearn.bash" ] || { echo "FAIL: $bld/travlearn.bash was not generated"; exit 1; }
[ -s "$bld/travlearn.1" ] || { echo "FAIL: $bld/travlearn.1 was not generated"; exit 1; }
# shellcheck disable=SC1091
. "$bld/travlearn.bash"
# complete WORDS...: what _travlearn offers for the last word
complete_words() {
    COMP_WORDS=("$@")
    COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
    COMPREPLY=()
    _travlearn
    echo "${COMPREPLY[*]}"
}
has() { # has "OFFERED" WORD...
    local got=$1
    shift
    for w in "$@"; do
        [[ " $got " == *" $w "* ]] || return 1
    done
}
got=$(complete_words travlearn re)
has "$got" replay || fail "'travlearn re' offers '$got'"
got=$(complete_words travlearn sim --sc)
[ "$got" = "--scenario" ] || fail "'sim --sc' offers '$got'"
got=$(complete_words travlearn replay log.mcap --)
has "$got" --verify --out --config --on-corrupt --help --quiet --verbose ||
    fail "'replay --' offers '$got'"
got=$(complete_words travlearn replay --on-corrupt "")
has "$got" skip stop || fail "'replay --on-corrupt' offers '$got'"
got=$(complete_words travlearn replay --on-corrupt = s)
has "$got" skip stop || fail "'replay --on-corrupt=s' offers '$got'"
got=$(complete_words travlearn import --pose-interp n)
[ "$got" = "nearest" ] || fail "'import --pose-interp n' offers '$got'"
mkdir -p "$tmp/dir/sub" && : >"$tmp/dir/file.mcap"
got=$(cd "$tmp/dir" && complete_words travlearn info fi)
[ "$got" = "file.mcap" ] || fail "'info fi' offers '$got' (files)"
got=$(cd "$tmp/dir" && complete_words travlearn demo --dir "")
[ "$got" = "sub" ] || fail "'demo --dir' offers '$got' (folders only)"
got=$(complete_words travlearn help e)
has "$got" eval || fail "'help e' offers '$got'"

# The man page: no troff warnings, and it reads as a man page.
if command -v groff >/dev/null; then
    groff -man -Tutf8 -ww -z "$bld/travlearn.1" 2>"$tmp/warn"
    [ -s "$tmp/warn" ] && fail "groff warns: $(head -5 "$tmp/warn")"
    groff -man -Tutf8 "$bld/travlearn.1" 2>/dev/null | sed 's/.\x08//g' >"$tmp/man.txt"
    grep -q -- "--on-corrupt skip|stop" "$tmp/man.txt" || fail "rendered page lacks replay's --on-corrupt"
    grep -q "EXIT STATUS" "$tmp/man.txt" || fail "rendered page lacks EXIT STATUS"
else
    echo "note: groff is absent: the man page is not rendered"
fi
# What the tool prints now is what the build installed.
run help --man | cmp -s - "$bld/travlearn.1" || fail "help --man differs from travlearn.1"
run help --completion bash | cmp -s - "$bld/travlearn.bash" || fail "completion differs"
run help --completion zsh >"$tmp/o" 2>&1
[ $? -eq 2 ] && grep -q "completion takes bash" "$tmp/o" || fail "--completion zsh: $(cat "$tmp/o")"

# Installed where man(1) and bash-completion look.
if command -v cmake >/dev/null; then
    if cmake --install "$bld" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1; then
        cmp -s "$tmp/prefix/share/man/man1/travlearn.1" "$bld/travlearn.1" ||
            fail "the man page is not installed in share/man/man1"
        cmp -s "$tmp/prefix/share/bash-completion/completions/travlearn" "$bld/travlearn.bash" ||
            fail "the completion is not installed in share/bash-completion/completions"
    else
        fail "cmake --install failed: $(tail -3 "$tmp/install.log")"
    fi
fi

if [ $fails -ne 0 ]; then
    echo "FAIL: $fails checks failed"
    exit 1
fi
echo "PASS: completion offers commands, options and values; the man page renders cleanly"
