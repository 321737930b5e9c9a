#!/bin/bash
# Many logs with GNU parallel, as the README's "Many logs on many machines"
# shows: one `eval --json` per log run by parallel (on this machine, and
# through --sshlogin with the local host ':' and the transfer options the
# multi-host command uses), then one `eval --merge`; the merged results
# must equal, byte for byte, those of one eval over all the logs.
# Skips when GNU parallel is not installed (scripts/setup.sh installs it).
set -u
. "$(dirname "$0")/../lib/tool.sh"
if ! command -v parallel >/dev/null 2>&1 || ! parallel --version 2>/dev/null | grep -q "GNU parallel"; then
    echo "SKIP: GNU parallel is not installed (Debian package 'parallel', see scripts/setup.sh)"
    exit 77
fi
eval_cmd="${TL_EMULATOR:-} $tool eval"

mkdir -p "$tmp/logs"
cd "$tmp" || exit 1
for s in fences desert posts; do
    if ! run sim --scenario "$s" --seed 2 --frames 24 --size 160x120 \
            --out "logs/$s.mcap" --gt "logs/$s.csv" >"$tmp/sim.txt" 2>&1; then
        echo "FAIL: sim $s"
        cat "$tmp/sim.txt"
        exit 1
    fi
done

fail() {
    echo "FAIL: $*"
    exit 1
}

# One machine, two jobs at a time.
parallel --will-cite -j2 --halt now,fail=1 --joblog jobs1.txt \
    $eval_cmd {} {.}.csv --json {.}.json ::: logs/*.mcap >par1.txt 2>&1 ||
    { cat par1.txt jobs1.txt; fail "parallel eval exited $?"; }
[ "$(tail -n +2 jobs1.txt | wc -l)" -eq 3 ] || fail "parallel ran $(tail -n +2 jobs1.txt | wc -l) jobs, not 3"
for s in fences desert posts; do
    [ -s "logs/$s.json" ] || fail "no logs/$s.json"
done
run eval --merge logs/desert.json logs/fences.json logs/posts.json --json merged.json >merge.txt 2>&1 ||
    { cat merge.txt; fail "eval --merge"; }
run eval logs/desert.mcap logs/desert.csv logs/fences.mcap logs/fences.csv \
    logs/posts.mcap logs/posts.csv --json direct.json >direct.txt 2>&1 || { cat direct.txt; fail "eval"; }
cmp merged.json direct.json || fail "the merged results differ from one eval over the three logs"
grep -q "^all (3 logs)" merge.txt || { cat merge.txt; fail "no total over 3 logs"; }
diff <(grep -v '^results: \|^travlearn eval: ' merge.txt) <(grep -v '^results: \|^travlearn eval: ' direct.txt) ||
    fail "the merged tables differ from one eval's"

# The several-machines form, with this machine as the only host (':'):
# the logs and truths sent, the results returned, the copies cleaned up.
rm -f logs/*.json
parallel --will-cite --sshlogin 2/: --transferfile {} --transferfile {.}.csv \
    --return {.}.json --cleanup --joblog jobs2.txt \
    $eval_cmd {} {.}.csv --json {.}.json ::: logs/*.mcap >par2.txt 2>&1 ||
    { cat par2.txt jobs2.txt; fail "parallel --sshlogin eval exited $?"; }
run eval --merge logs/desert.json logs/fences.json logs/posts.json --json merged2.json >/dev/null 2>&1 ||
    fail "eval --merge after --sshlogin"
cmp merged2.json direct.json || fail "the --sshlogin run's merged results differ"
echo "PASS: GNU parallel ran eval --json on 3 logs (locally and via --sshlogin :), --merge equals one eval"
