#!/usr/bin/env bash
# Cold and warm start-up of `umbra render` with the pipeline cache
# (src/vk/pipeline_cache.rs): the wall time of whole runs, median of RUNS
# each, cold and warm alternating in one run of this script (these
# machines are shared and noisy). Cold: the cache file removed before the
# run; warm: the file the cold run before it wrote. The cache lives in a
# temporary directory (UMBRA_PIPELINE_CACHE), never the user's.
#
# Mesa's own shader cache (~/.cache/mesa_shader_cache) would warm both
# kinds of run alike; MESA_SHADER_CACHE_DISABLE=true (the default here)
# leaves umbra's cache the only difference. MESA=keep keeps Mesa's.
#
# Run: benches/pipeline-cache-startup.sh [BINARY [ARGS OF umbra render...]]
#      (BINARY defaults to target/debug/umbra; build it first)
set -euo pipefail
bin=${1:-target/debug/umbra}
shift || true
runs=${RUNS:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export UMBRA_PIPELINE_CACHE="$work/cache"
if [ "${MESA:-off}" != keep ]; then
    export MESA_SHADER_CACHE_DISABLE=true
fi

# One run of `umbra render ARGS...`; appends its wall time in milliseconds
# to the file $1.
run() {
    local into=$1 start end
    shift
    start=$(date +%s%N)
    "$bin" render --out "$work/out.png" "$@" >/dev/null
    end=$(date +%s%N)
    echo $(((end - start) / 1000000)) >>"$into"
}

median() {
    sort -n "$1" | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

for _ in $(seq "$runs"); do
    rm -rf "$UMBRA_PIPELINE_CACHE"
    run "$work/cold" "$@"
    run "$work/warm" "$@"
done
bytes=$(stat -c %s "$UMBRA_PIPELINE_CACHE"/*.bin)
echo "umbra render $* ($bin, Mesa shader cache ${MESA:-off})"
for kind in cold warm; do
    echo "$kind ms: $(tr '\n' ' ' <"$work/$kind") median $(median "$work/$kind")"
done
echo "cache file: $bytes bytes (24 of umbra's envelope, then the driver's data)"
