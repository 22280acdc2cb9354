#!/bin/sh
# run_bench.sh BENCH_EVAL: the `bench` target. Instructions per eval by callgrind (the
# difference of two runs of different length, minus the harness loop), ns per eval by the
# clock (best of 5), for fixed point, double and float; then the lookup-table models 1..3
# next to the fixed-point analytical model, with their table bytes.
set -eu
bin=$1
. "$(dirname "$0")/callgrind.sh"
per_eval() { echo $(( ($(ir "$bin" "$1" 200000) - $(ir "$bin" "$1" 100000)) )) ; }
loop=$(per_eval loop)
echo "## bench: one eval of the analytical model (13)-(14), VI-3 tire, slips over -14..14 deg"
echo
echo "| variant | instructions/eval (callgrind, net of loop) | ratio to fixed | ns/eval (host, net of loop) | ratio to fixed |"
echo "|---|---|---|---|---|"
timing=$("$bin")
fixed_ir=$(( $(per_eval fixed) - loop ))
fixed_ns=$(printf '%s\n' "$timing" | awk '$2 == "fixed" { print $5 }')
for v in fixed double float; do
    net=$(( $(per_eval $v) - loop ))
    ns=$(printf '%s\n' "$timing" | awk -v v=$v '$2 == v { print $5 }')
    echo "$v $net $fixed_ir $ns $fixed_ns" | awk '{ printf "| %s | %.2f | %.2f | %.2f | %.2f |\n",
        $1, $2 / 100000, $2 / $3, $4, ($5 > 0 ? $4 / $5 : 0) }'
done
echo
echo "## bench: the lookup-table models (sat_lut_model_eval), VI-3 tire, slips over 1.1 x each model's range"
echo
echo "| model | instructions/eval (callgrind, net of loop) | ratio to analytic fixed | ns/eval (host, net of loop) | table bytes (arrays + index + sat_lut_t) | layout | goal (<= 2x, <= 1 KiB) |"
echo "|---|---|---|---|---|---|---|"
sizes=$("$bin" --sizes)
for k in 1 2 3; do
    net=$(( $(per_eval lut$k) - loop ))
    ns=$(printf '%s\n' "$timing" | awk -v v=lut$k '$2 == v { print $5 }')
    sz=$(printf '%s\n' "$sizes" | awk -v v=lut$k '$2 == v { print $3, $4, $5 }')
    echo "lut$k $net $fixed_ir $ns $sz" | awk '{ name = ($1 == "lut1" ? "1 parabola (2)" : ($1 == "lut2" ? "2 Smiley-Horne (3)-(5)" : "3 measured example"));
        printf "| %s | %.2f | %.2f | %.2f | %d | %s, %d entries | %s |\n", name, $2 / 100000, $2 / $3, $4, $5, $6, $7,
            ($2 <= 2 * $3 && $5 <= 1024 ? "met" : "NOT met") }'
done
