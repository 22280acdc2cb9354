#!/bin/sh
# check_symbols.sh NM FILE...: fails (exit 1) when the objects need an external symbol that
# they do not define themselves and that is not in the allow-list, printing the offenders.
nm=$1; shift
# _GLOBAL_OFFSET_TABLE_: made by the linker itself when PIC code reads a global of another
# object (lib/ is PIC for libsat_py.so; sat_empirical.c reads the const tables): no dependency.
allowed='^(memset|memcpy|_GLOBAL_OFFSET_TABLE_)$'
defined=$("$nm" -g --defined-only "$@" | awk 'NF == 3 { print $3 }' | sort -u)
undefined=$("$nm" -u "$@" | awk 'NF { print $NF }' | grep -v ':$' | sort -u)
external=$(printf '%s\n' "$undefined" | grep -Fxv -e "$(printf '%s\n' "$defined")" | grep -v '^$')
bad=$(printf '%s\n' "$external" | grep -Ev "$allowed" | grep -v '^$')
if [ -n "$bad" ]; then
    echo "external symbols not allowed in lib/:"; printf '  %s\n' $bad
    exit 1
fi
echo "lib/ needs only: $(printf '%s ' $external)"
