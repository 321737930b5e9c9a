#!/usr/bin/env bash
# The real development frames (../shared/devdata) as an evaluation set:
# import every folder, map the person's labels (test/data/devdata/, made on
# the native images) into the log's pixels, and evaluate all the logs in one
# run from the library defaults (nothing tuned).
#
#   scripts/devdata_eval.sh [--build DIR] [--out DIR] [--devdata DIR] [--ablation]
#                           [-- IMPORT_OPTIONS...]
#
# Camera mounting: from the folder's SOURCE.md where it gives one (KITTI:
# image_02 about 1.65 m above the ground, level), else the importer's ground
# fit. Frames larger than the build's capacity (1920 x 1200) are fitted to it
# by the importer. Extra import options (after --) apply to every folder,
# e.g. -- --step 1. Prints the eval tables; writes OUT/devdata.json.
# Exits 77 (skipped) when the development data is absent.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$root/build
out=
devdata=${TL_DEVDATA:-$root/../shared/devdata}
eval_opts=()
import_extra=()
while [ $# -gt 0 ]; do
    case $1 in
        --build) build=$2; shift 2 ;;
        --out) out=$2; shift 2 ;;
        --devdata) devdata=$2; shift 2 ;;
        --ablation) eval_opts+=(--ablation); shift ;;
        --) shift; import_extra=("$@"); break ;;
        -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
        *) echo "devdata_eval.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
tool=$build/travlearn
labels=$root/test/data/devdata
if [ ! -d "$devdata" ]; then
    echo "devdata_eval.sh: skipped: no development data at $devdata" >&2
    exit 77
fi
if [ ! -x "$tool" ]; then
    echo "devdata_eval.sh: no $tool (build first, or --build DIR)" >&2
    exit 2
fi
if [ -z "$out" ]; then
    out=$(mktemp -d "${TMPDIR:-/tmp}/tl_devdata.XXXXXX")
fi
mkdir -p "$out"

# folder  mounting (empty: fit the ground plane)
folders=(
    "kitti_0926_sfnd height=1.65,pitch=0,roll=0"
    "rellis_example -"
    "rellis_example_960 -"
    "monoforce_husky -"
    "monoforce_marv -"
    "monoforce_tradr -"
)
pairs=()
for entry in "${folders[@]}"; do
    read -r name mount <<<"$entry"
    dir=$devdata/$name
    mount_opt=()
    [ "$mount" != "-" ] && mount_opt=(--mount "$mount")
    "$tool" import --folder "$dir" --camera-info "$dir/camera_info.yaml" --depth-scale 1000 \
        "${mount_opt[@]}" --gt "$labels/$name.csv" --gt-out "$out/$name.gt.csv" \
        --out "$out/$name.mcap" --quiet "${import_extra[@]}" >"$out/$name.import.txt"
    pairs+=("$out/$name.mcap" "$out/$name.gt.csv")
done
"$tool" eval "${pairs[@]}" "${eval_opts[@]}" --json "$out/devdata.json" --out "$out/points.csv" \
    2>"$out/eval.stderr.txt"
echo "devdata: logs, ground truth and results in $out"
