#!/usr/bin/env bash
# No circles between files: in the compiled libraries, no source file calls
# (or reads data of) another that, directly or through others, calls it
# back. Files that call each other in a circle are one piece of logic cut in
# the wrong place; a one-way graph is what lets a reader take the files
# bottom-up.
#   file_cycles.sh <nm> <library.a>...
# Reads each object's defined and undefined global symbols with nm, builds
# the file graph (object A -> object B when A uses a symbol B defines) and
# prints every strongly connected set of more than one file. Exit 1 if there
# is any.
set -u
nm=$1; shift
[ $# -gt 0 ] || { echo "usage: file_cycles.sh <nm> <library.a>..."; exit 2; }
for lib in "$@"; do
    [ -f "$lib" ] || { echo "FAIL: no library $lib"; exit 1; }
done

"$nm" -A "$@" 2>/dev/null | awk '
    # "lib.a:obj.o:0000 T name" or "lib.a:obj.o:         U name"
    NF < 2 { next }
    {
        n = split($1, part, ":")
        obj = part[n - 1]
        lib = part[1]; sub(/.*\//, "", lib); sub(/^lib/, "", lib); sub(/\.a$/, "", lib)
        sub(/\.(c|cpp)\.o$/, "", obj); sub(/\.o$/, "", obj)
        file = lib "/" obj
        files[file] = 1
        if (NF == 3) { type = $2; sym = $3 } else { type = $(NF - 1); sym = $NF }
        if (type == "U") { uses[file, ++nuse[file]] = sym }
        else if (type ~ /^[TDBRCGSVW]$/ && !(sym in owner)) { owner[sym] = file }
    }
    END {
        nf = 0
        for (f in files) idx[f] = ++nf; 
        for (f in files) name[idx[f]] = f
        for (f in files) for (i = 1; i <= nuse[f]; i++) {
            s = uses[f, i]
            if ((s in owner) && owner[s] != f) {
                a = idx[f]; b = idx[owner[s]]
                if (!((a, b) in edge)) { edge[a, b] = s; succ[a, ++nsucc[a]] = b }
            }
        }
        # reach[a, b]: b reachable from a (DFS from every node; graphs are small).
        for (a = 1; a <= nf; a++) {
            top = 0; stack[++top] = a
            delete seen; seen[a] = 1
            while (top > 0) {
                x = stack[top--]
                for (i = 1; i <= nsucc[x]; i++) {
                    y = succ[x, i]
                    if (!(y in seen)) { seen[y] = 1; reach[a, y] = 1; stack[++top] = y }
                }
            }
        }
        bad = 0
        for (a = 1; a <= nf; a++) {
            if (a in done) continue
            set = name[a]; members = 1
            for (b = a + 1; b <= nf; b++)
                if (((a, b) in reach) && ((b, a) in reach)) { set = set " " name[b]; done[b] = 1; members++ }
            if (members > 1) {
                bad++
                printf "FAIL: files in a circle: %s\n", set
                for (x = 1; x <= nf; x++) for (y = 1; y <= nf; y++)
                    if (((x, y) in edge) && index(" " set " ", " " name[x] " ") && index(" " set " ", " " name[y] " "))
                        printf "    %s -> %s (%s)\n", name[x], name[y], edge[x, y]
            }
        }
        printf "file_cycles: %d files, %d circle(s)\n", nf, bad
        exit bad > 0 ? 1 : 0
    }'
