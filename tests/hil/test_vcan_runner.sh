#!/usr/bin/env bash
# Self-check of tests/hil/vcan-run. All checks share ONE run of the runner
# (in vm mode that is one VM boot, ~15-30 s):
#   1. vcan0 exists in COMMAND's environment and COMMAND's exit status (7)
#      comes back through the runner;
#   2. COMMAND's stdout reaches the caller (a marker line);
#   3. a frame sent with cansend on vcan0 is received by candump there;
#   4. in the VM (a real kernel with vcan), the runner's native path: with vcan0
#      deleted, `vcan-run --mode native` creates it, runs COMMAND (exit status
#      5 back) and deletes it again. Skipped when the outer run is native: the
#      vcan0 there may be the machine's own.
# Usage: tests/hil/test_vcan_runner.sh [vcan-run options, e.g. --mode vm]
set -u
here=$(cd "$(dirname "$0")" && pwd)

# candump/cansend run from the host filesystem, also in the VM.
if ! command -v cansend >/dev/null || ! command -v candump >/dev/null; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
        -o DPkg::Lock::Timeout=900 can-utils >/dev/null ||
        { echo "test_vcan_runner: cannot install can-utils" >&2; exit 2; }
fi

out=$(mktemp)
trap 'rm -f "$out"' EXIT

# candump must be listening before the frame is sent; under TCG it may start
# slowly, so resend until it has exited after its one frame (at most ~10 s).
guest='
echo VCAN_RUN_MARKER_42
ip -details link show vcan0 | grep -q vcan && had_vcan=1
dump=$(mktemp)
candump -n 1 vcan0 >"$dump" 2>&1 &
pid=$!
for i in $(seq 20); do
    sleep 0.5
    kill -0 $pid 2>/dev/null || break
    cansend vcan0 123#DEADBEEF
done
kill $pid 2>/dev/null; wait $pid
echo "DUMP: $(cat "$dump")"; rm -f "$dump"
if [ "$VCAN_RUN_MODE" = vm ]; then
    PATH="$PATH:/usr/sbin:/sbin"
    ip link del vcan0
    tests/hil/vcan-run --mode native -- sh -c "[ \"\$VCAN_RUN_MODE\" = native ] &&
        ip -details link show vcan0 | grep -q \"vcan\" && ip link show vcan0 | grep -q UP && exit 5"
    rc=$?
    ip link show vcan0 >/dev/null 2>&1 && after=present || after=absent
    echo "NESTED: rc=$rc vcan0 after: $after"
else
    echo "NESTED: skipped (outer run is $VCAN_RUN_MODE)"
fi
[ -n "$had_vcan" ] && exit 7
'
"$here/vcan-run" "$@" -- sh -c "$guest" >"$out"
rc=$?
cat "$out"

pass=0 fail=0
check() {  # check NAME CONDITION...
    local name=$1; shift
    if "$@"; then echo "ok   - $name"; pass=$((pass + 1))
    else echo "FAIL - $name"; fail=$((fail + 1)); fi
}
check "vcan0 exists and exit status 7 propagates (got $rc)" test "$rc" -eq 7
check "COMMAND output reaches the caller" grep -q '^VCAN_RUN_MARKER_42$' "$out"
check "candump received cansend's 123#DEADBEEF" \
    grep -Eq '^DUMP: .*vcan0 +123 +\[4\] +DE AD BE EF' "$out"
if grep -q '^NESTED: skipped' "$out"; then
    echo "skip - native path in the VM (the outer run is native)"
else
    check "native path on a kernel with vcan: created, exit 5 back, deleted" \
        grep -q '^NESTED: rc=5 vcan0 after: absent$' "$out"
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
