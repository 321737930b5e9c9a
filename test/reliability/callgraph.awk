# The core's stack use and call graph, from gcc's -fstack-usage (.su) and
# -fcallgraph-info=su (.ci) files (read by core_stack.sh and
# core_baremetal.sh; not a test itself).
#   awk -v fn_limit=BYTES -v path_limit=BYTES -f callgraph.awk *.su *.ci
# Fails (exit 1) when
#  - a function's frame is larger than fn_limit, or not statically bounded
#    (gcc's "dynamic" without "bounded": a VLA or alloca);
#  - a function calls itself, directly or through others (recursion: MISRA
#    C 17.2, Zephyr's rule): the cycle is printed;
#  - the deepest call chain from any function (the sum of the frames on
#    it) is larger than path_limit;
#  - two functions share a name (the graph would be ambiguous).
# Calls to what the core does not define (mem*, compiler helpers, and the
# caller's stage hook through a pointer) count as leaves of no stack: they
# are listed, with who calls them.
BEGIN { FS = "\t"; bad = 0 }

FILENAME ~ /\.su$/ {
    n = split($1, loc, ":")
    name = loc[n]
    if (name in frame) { printf "FAIL: two functions named %s\n", name; bad = 1 }
    frame[name] = $2 + 0
    qual[name] = $3
    where[name] = loc[1] ":" loc[2]
    next
}

FILENAME ~ /\.ci$/ && /^edge:/ {
    s = $0; sub(/.*sourcename: "/, "", s); sub(/".*/, "", s)
    t = $0; sub(/.*targetname: "/, "", t); sub(/".*/, "", t)
    # A static function's title is "path:name"; .su files name it plainly.
    sub(/.*:/, "", s)
    sub(/.*:/, "", t)
    if (!((s, t) in seen_edge)) {
        seen_edge[s, t] = 1
        nout[s]++
        out[s, nout[s]] = t
    }
    next
}

function dfs(f, depth,   i, t, d, best, bpath, k, cyc) {
    if (state[f] == 1) {
        if (cycle == "") {
            cyc = f
            for (k = depth - 1; k >= 1 && stk[k] != f; k--) cyc = stk[k] " -> " cyc
            cycle = f " -> " cyc
        }
        return 0
    }
    if (state[f] == 2) return worst[f]
    state[f] = 1
    stk[depth] = f
    best = 0; bpath = ""
    for (i = 1; i <= nout[f]; i++) {
        t = out[f, i]
        if (!(t in frame)) {
            if (!((t, f) in ext_seen)) {
                ext_seen[t, f] = 1
                if (t in ext) ext[t] = ext[t] ", " f
                else ext[t] = f
            }
            continue
        }
        d = dfs(t, depth + 1)
        if (d > best) { best = d; bpath = wpath[t] }
    }
    worst[f] = frame[f] + best
    wpath[f] = f "(" frame[f] ")" (bpath != "" ? " > " bpath : "")
    state[f] = 2
    return worst[f]
}

END {
    nf = 0
    for (f in frame) {
        nf++
        if (frame[f] > fn_limit) {
            printf "FAIL: %s (%s) uses %d bytes of stack, the limit is %d\n", f, where[f], frame[f], fn_limit
            bad = 1
        }
        if (qual[f] ~ /dynamic/ && qual[f] !~ /bounded/) {
            printf "FAIL: %s (%s) has an unbounded frame (%s)\n", f, where[f], qual[f]
            bad = 1
        }
    }
    if (nf == 0) { print "FAIL: no stack usage files read"; exit 1 }
    deepest = ""; dmax = 0
    for (f in frame) {
        cycle = ""
        d = dfs(f, 1)
        if (cycle != "") { printf "FAIL: recursion: %s\n", cycle; bad = 1 }
        if (d > dmax) { dmax = d; deepest = f }
    }
    # The largest frames, for the record.
    printf "stack: %d functions; largest frames:", nf
    for (k = 0; k < 5; k++) {
        m = -1; mf = ""
        for (f in frame) if (!(f in shown) && frame[f] > m) { m = frame[f]; mf = f }
        if (mf == "") break
        shown[mf] = 1
        printf " %s %d%s", mf, m, (qual[mf] != "static" ? " (" qual[mf] ")" : "")
    }
    printf "\n"
    printf "stack: deepest call chain %d bytes (limit %d): %s\n", dmax, path_limit, wpath[deepest]
    if (dmax > path_limit) { printf "FAIL: the deepest call chain exceeds %d bytes\n", path_limit; bad = 1 }
    for (t in ext) printf "stack: calls outside the core (no stack counted): %s from %s\n", t, ext[t]
    printf "call graph: no recursion%s\n", bad ? " check failed (see above)" : " (every chain is finite)"
    exit bad
}
