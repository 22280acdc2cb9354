#!/bin/sh
# run_bench_xcp.sh BENCH_XCP: the `bench_xcp_run` target. Instructions per loop tick of each
# case of tests/bench/bench_xcp_cases.h by callgrind (the difference of two runs of different
# length, minus the same runs without the tick), and the XCP slave's share: the case minus
# the tick of the loop without XCP (idle_no_xcp). docs/xcp.md, "Time per tick", has the table.
set -eu
bin=$1
. "$(dirname "$0")/callgrind.sh"
# ir BIN VARIANT ITERS of callgrind.sh runs BIN --variant V --iters N; here the variant is a case
case_ir() { _cg=$(mktemp -d)
    valgrind --tool=callgrind --callgrind-out-file="$_cg/cg" "$bin" --case "$1" $2 --iters "$3" \
        >/dev/null 2>"$_cg/log" || { cat "$_cg/log" >&2; exit 1; }
    sed -n 's/^summary: *//p' "$_cg/cg"; rm -rf "$_cg"; }
per() { echo $(( $(case_ir "$1" "$2" 2000) - $(case_ir "$1" "$2" 1000) )); }
echo "## bench_xcp: one loop tick (10 ms period, every tick an event of channel 0) per case"
echo
echo "| case | instructions/tick (callgrind, net of harness) | of it the XCP slave (minus idle_no_xcp) |"
echo "|---|---|---|"
base=
for c in idle_no_xcp idle short_upload upload_meas download commit checksum daq worst checksum_table load_table; do
    n=$(( $(per "$c" "") - $(per "$c" --harness) ))
    [ -n "$base" ] || base=$n
    echo "$c $n $base" | awk '{ printf "| %s | %.1f | %.1f |\n", $1, $2 / 1000, ($2 - $3) / 1000 }'
done
