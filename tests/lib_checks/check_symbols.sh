#!/bin/sh
# check_symbols.sh NM FILE...: fails (exit 1) when the objects need an external symbol that
# they do not define themselves and that is not in the allow-list, printing the offenders.
nm=$1; shift
# _GLOBAL_OFFSET_TABLE_: made by the linker itself when PIC code reads a global of another
# object (lib/ built as PIC, as a consumer's CMAKE_POSITION_INDEPENDENT_CODE may ask;
# sat_empirical.c reads the const tables): no dependency.
allowed='^(memset|memcpy|_GLOBAL_OFFSET_TABLE_)$'
# nm's own failure (a missing file, a list passed as one argument) fails the check
if ! def_out=$("$nm" -g --defined-only "$@") || ! undef_out=$("$nm" -u "$@"); then
    echo "check_symbols: $nm failed on: $*" >&2
    exit 2
fi
defined=$(printf '%s\n' "$def_out" | awk 'NF == 3 { print $3 }' | sort -u)
undefined=$(printf '%s\n' "$undef_out" | awk 'NF { print $NF }' | grep -v ':$' | sort -u)
external=$(printf '%s\n' "$undefined" | grep -Fxv -e "$(printf '%s\n' "$defined")" | grep -v '^$')
bad=$(printf '%s\n' "$external" | grep -Ev "$allowed" | grep -v '^$')
if [ -n "$bad" ]; then
    echo "external symbols not allowed in lib/:"; printf '  %s\n' $bad
    exit 1
fi
echo "lib/ needs only: $(printf '%s ' $external)"
