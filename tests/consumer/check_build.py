#!/usr/bin/env python3
"""check_build.py: the checkout's own build as a user configures it for a product.

  check_build.py --cmake CMAKE --cc CC --generator G --nm NM --root ROOT --work DIR
      Configures ROOT into DIR with no build type, -DSAT_BUILD_TESTS=OFF and -DSAT_WITH_XCP=OFF,
      and checks: the build type is Release and lib/ compiles with its -O3; no target is an
      executable or a shared library (no test, no Python binding, and no eps-sim, which serves
      the XCP slave); then builds sat::sat and sat::eps (and the core's no-OS check, with
      -Werror) and checks that neither archive holds an XCP member or symbol, defined or
      called; and that a consumer linked against them (on the fake port) is refused a cfg.xcp
      and runs without one (no_xcp_consumer.c).
  check_build.py --nm NM --no-xcp-in ARCHIVE...
      The archive check alone (its negative control: the default build's libeps_core.a).
About 5 s on 2 cores. Exit 0 when every check holds, 1 with the first that does not.
"""
import argparse
import pathlib
import sys

from cmake_tree import Failed, cache, compile_command, configure, fresh, main, run, targets, xcp_symbols

HERE = pathlib.Path(__file__).resolve().parent


def no_xcp_in(nm: str, archives: list[pathlib.Path]) -> None:
    for a in archives:
        found = xcp_symbols(nm, a)
        if found:
            raise Failed(f"{a} holds XCP code:\n  " + "\n  ".join(found[:20]))
        print(f"check_build: {a.name}: no XCP member or symbol")


def product_build(a) -> None:
    work = fresh(a.work)
    build = work / "build"
    configure(a.cmake, build, ["-S", a.root, "-G", a.generator, f"-DCMAKE_C_COMPILER={a.cc}",
                               "-DSAT_BUILD_TESTS=OFF", "-DSAT_WITH_XCP=OFF", "-DSAT_A2L=OFF"])
    build_type = cache(build, "CMAKE_BUILD_TYPE")
    if build_type != "Release":
        raise Failed(f"no build type given: CMAKE_BUILD_TYPE is {build_type!r}, not Release")
    cmd = compile_command(build, "lib/src/sat_analytic.c")
    if " -O3" not in cmd:
        raise Failed(f"lib/ compiles without Release's -O3: {cmd}")
    print("check_build: no build type given: Release, lib/ at -O3")
    made = targets(build)
    wrong = sorted(f"{n} ({t})" for n, t in made.items()
                   if t in ("EXECUTABLE", "SHARED_LIBRARY", "MODULE_LIBRARY"))
    if wrong:
        raise Failed("SAT_BUILD_TESTS=OFF and SAT_WITH_XCP=OFF still build " + ", ".join(wrong))
    for need in ("sat", "eps_core"):
        if made.get(need) != "STATIC_LIBRARY":
            raise Failed(f"no static library {need}: {made}")
    print(f"check_build: SAT_BUILD_TESTS=OFF, SAT_WITH_XCP=OFF: {len(made)} targets, no "
          "executable, no shared library (no eps-sim)")
    # eps_core_no_os: the same sources with the OS, float and stdio names poisoned (-Werror)
    run([a.cmake, "--build", build, "--target", "sat", "eps_core", "eps_core_no_os"])
    archives = [build / "lib" / "libsat.a", build / "firmware" / "libeps_core.a"]
    no_xcp_in(a.nm, archives)
    exe = work / "no_xcp_consumer"
    fake = a.root / "firmware" / "port" / "fake"
    run([a.cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic",
         f"-I{a.root}/lib/include", f"-I{a.root}/firmware/include", f"-I{fake}",
         HERE / "no_xcp_consumer.c", fake / "eps_port_fake.c", archives[1], archives[0],
         "-o", exe])
    out = run([exe]).stdout.strip()
    print(f"check_build: {out}")


def cli() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--nm", required=True)
    ap.add_argument("--no-xcp-in", nargs="+", type=pathlib.Path)
    ap.add_argument("--cmake")
    ap.add_argument("--cc")
    ap.add_argument("--generator")
    ap.add_argument("--root", type=pathlib.Path)
    ap.add_argument("--work", type=pathlib.Path)
    a = ap.parse_args()
    if a.no_xcp_in:
        no_xcp_in(a.nm, a.no_xcp_in)
    elif None in (a.cmake, a.cc, a.generator, a.root, a.work):
        ap.error("--cmake, --cc, --generator, --root and --work, or --no-xcp-in")
    else:
        product_build(a)


if __name__ == "__main__":
    sys.exit(main(cli))
