# callgrind.sh: sourced by the bench scripts. ir BIN VARIANT ITERS prints the total number of
# instructions callgrind counts for one run of a bench program (`BIN --variant V --iters N`);
# the scripts take the difference of two run lengths, so start-up costs cancel out.
command -v valgrind >/dev/null || { echo "bench: valgrind not found (apt-get install valgrind)"; exit 2; }
ir() {
    _cg=$(mktemp -d)
    valgrind --tool=callgrind --callgrind-out-file="$_cg/cg" "$1" --variant "$2" --iters "$3" \
        >/dev/null 2>"$_cg/log"
    sed -n 's/^summary: *//p' "$_cg/cg"
    rm -rf "$_cg"
}
