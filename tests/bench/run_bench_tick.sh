#!/bin/sh
# run_bench_tick.sh BENCH_TICK: the `bench_tick` target. Instructions per loop tick (one
# SAT_SLIP_CMD received, checked, both wheels evaluated, SAT_TORQUE sent) by callgrind (the
# difference of two runs of different length, minus the harness), ns per tick by the clock.
# Goal on target: <= 1000 cycles on a 100 MHz Cortex-M4 (1 % of a 1 ms tick), measured in
# a Cortex-M build; host instructions are an indication, not that number.
set -eu
bin=$1
. "$(dirname "$0")/callgrind.sh"
per() { echo $(( $(ir "$bin" "$1" 20000) - $(ir "$bin" "$1" 10000) )); }
tick=$(per tick)
harness=$(per harness)
timing=$("$bin")
echo "## bench_tick: one loop tick = 1 SAT_SLIP_CMD in, E2E check, model 0 on both wheels, SAT_TORQUE out"
echo
echo "| instructions/tick (callgrind, net of harness) | ns/tick (host, net of harness) | goal on Cortex-M4 |"
echo "|---|---|---|"
echo "$tick $harness $timing" | awk '{ printf "| %.1f | %.2f | <= 1000 cycles |\n", ($1 - $2) / 10000, $8 }'
