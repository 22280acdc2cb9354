#!/bin/sh
# check_layers.sh CC HEADER [ALLOWED...]: HEADER (a path under lib/) compiles on its own (C99,
# -Werror) and the headers of lib/ it pulls in, directly or not, are exactly ALLOWED (file
# names; none = it depends on nothing of the library). Holds lib/ to its one-way include graph
# (the overview of lib/include/sat/sat.h): a lower header that includes a higher one fails.
cc=$1; header=$2; shift 2
lib=$(cd "$(dirname "$0")/../../lib" && pwd)
# -H lists every header opened, one per line on stderr, prefixed with dots for the depth
if ! out=$("$cc" -std=c99 -Wall -Wextra -Werror -Wno-unused-function -fsyntax-only -H \
           -I"$lib/include" -I"$lib/src" -x c "$header" 2>&1); then
    echo "check_layers: $header does not compile on its own:"; printf '%s\n' "$out"
    exit 1
fi
got=$(printf '%s\n' "$out" | sed -n 's/^\.\.* //p' | grep "^$lib/" | sed 's|.*/||' | sort -u)
want=$(printf '%s\n' "$@" | grep -v '^$' | sort -u)
if [ "$got" != "$want" ]; then
    echo "check_layers: $(basename "$header") includes [$(echo $got)], its layer allows [$(echo $want)]"
    exit 1
fi
echo "check_layers: $(basename "$header") -> [$(echo $got)]"
