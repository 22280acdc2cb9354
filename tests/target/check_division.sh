#!/bin/sh
# check_division.sh OBJDUMP FUNCTIONS HELPERS FILE...: fails (exit 1) when a function of the
# objects or archives whose name matches the extended regex FUNCTIONS calls or jumps to a
# run-time library helper whose name matches HELPERS, and lists those calls. On 32-bit Arm a
# 64-bit division (and on the M0+, which has no divide instruction, any division) is a call to
# libgcc (__aeabi_uldivmod, __aeabi_ldivmod, __aeabi_uidiv, ...), which the host's nm check
# cannot see: x86-64 divides natively.
objdump=$1 functions=$2 helpers=$3
shift 3
if ! out=$("$objdump" -dr --no-show-raw-insn "$@" 2>&1); then
    echo "check_division: $objdump failed on: $*" >&2
    exit 2
fi
calls=$(printf '%s\n' "$out" | awk -v fre="^<($functions)>:\$" -v hre="^($helpers)\$" '
    /^[0-9a-f]+ <[^>]+>:$/ { fn = $2; next }
    /R_ARM_(THM_)?(CALL|JUMP24|JUMP19|PC22)/ { if (fn ~ fre && $NF ~ hre) print fn " " $NF }' |
    sort | uniq -c)
functions_seen=$(printf '%s\n' "$out" | grep -cE "^[0-9a-f]+ <($functions)>:\$")
if [ "$functions_seen" -eq 0 ]; then
    echo "check_division: no function matches $functions" >&2
    exit 2
fi
if [ -n "$calls" ]; then
    echo "calls to $helpers:"
    printf '%s\n' "$calls"
    exit 1
fi
echo "$functions_seen functions matching $functions: no call to $helpers"
