#!/usr/bin/env bash
# The lecture's bake table for the Cornell box (section 51.7) with two
# binaries in one run: `umbra bake cornell --elements N` at the lecture's
# four sizes, baseline then new at each size (these machines are shared and
# noisy: the two runs of a size are neighbours in time). Prints a markdown
# table of each binary's t_G, t_solve and total wall time (the whole
# process) and the ratios baseline / new; from the new binary also a step
# of the solve and a copy of G's entries, in GPU milliseconds, when its
# table has them. The lightmaps go to a temporary directory.
#
# Run: benches/bake-table.sh BASE_BIN NEW_BIN
#      (SIZES="12800 26000" for fewer sizes; build NEW_BIN with
#      `cargo build --release` first)
set -euo pipefail
if [ $# -ne 2 ]; then
    echo "usage: $0 BASE_BIN NEW_BIN" >&2
    exit 2
fi
base=$(realpath "$1")
new=$(realpath "$2")
sizes=${SIZES:-12800 26000 98000 171000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One bake at $2 elements with binary $1: prints its table's header line,
# its row, and the wall seconds, one a line.
bake() {
    local start end out
    start=$(date +%s%N)
    # The baseline's hemicube and macroelements (the defaults before they
    # became 48 and 2), so that both binaries bake the same rows.
    out=$(cd "$work" && "$1" bake cornell --elements "$2" --hemicube 36 --macro 4 --lightmap "$work/lightmap.exr")
    end=$(date +%s%N)
    echo "$out" | grep '^| n |'
    echo "$out" | grep -E '^\| [0-9]'
    awk -v ns=$((end - start)) 'BEGIN { printf "%.2f\n", ns / 1e9 }'
}

# The column named $3 of row $2 under header $1 (markdown table lines).
column() {
    awk -v header="$1" -v row="$2" -v name="$3" 'BEGIN {
        n = split(header, h, "|"); split(row, r, "|")
        for (i = 1; i <= n; i++) {
            gsub(/^ +| +$/, "", h[i]); gsub(/^ +| +$/, "", r[i])
            if (h[i] == name) { print r[i]; exit }
        }
        print "-"
    }'
}

ratio() {
    awk -v a="$1" -v b="$2" 'BEGIN { if (b + 0 > 0) printf "%.1f", a / b; else print "-" }'
}

echo "| n | m | nonzeros of G | t_G s base | t_G s new | ratio | t_solve s base | t_solve s new | ratio | total s base | total s new | ratio | step ms new | copy of G ms new |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for n in $sizes; do
    mapfile -t b < <(bake "$base" "$n")
    mapfile -t w < <(bake "$new" "$n")
    col() { column "$1" "$2" "$3"; }
    bg=$(col "${b[0]}" "${b[1]}" "t_G s") ng=$(col "${w[0]}" "${w[1]}" "t_G s")
    bs=$(col "${b[0]}" "${b[1]}" "t_solve s") ns=$(col "${w[0]}" "${w[1]}" "t_solve s")
    echo "| $(col "${w[0]}" "${w[1]}" "n") | $(col "${w[0]}" "${w[1]}" "m") | $(col "${w[0]}" "${w[1]}" "nonzeros of G") \
| $bg | $ng | $(ratio "$bg" "$ng") | $bs | $ns | $(ratio "$bs" "$ns") | ${b[2]} | ${w[2]} | $(ratio "${b[2]}" "${w[2]}") \
| $(col "${w[0]}" "${w[1]}" "step ms") | $(col "${w[0]}" "${w[1]}" "copy of G ms") |"
done
