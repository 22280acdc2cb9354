#!/usr/bin/env python3
"""check_cross.py CHECK --root ROOT --work DIR [...]: installing for Cortex-M as
docs/integration.md ("Installing for Cortex-M", "Files to copy into an IDE project") says.
Needs arm-none-eabi-gcc (host_tools/setup --cross); without it the check is skipped (exit 77).

  missing-flags --cmake CMAKE --generator G
      ROOT configured with the toolchain file and no SAT_ARM_CPU_FLAGS fails with one error,
      the toolchain file's, which names SAT_ARM_CPU_FLAGS, and nothing after it (no "unable to
      find a build program"); the same build tree then configures with the flags.
  install --cmake CMAKE --generator G
      The preset cortex-m4f with -DSAT_BUILD_TESTS=OFF: no executable among its targets (no
      test image); built, installed into a prefix (the libraries for the M4F's hard-float ABI,
      the headers, the CMake package), and examples/find_package built against that prefix for
      the M4F with the same toolchain file.
  copy [--cflags FLAGS] --lib-sources F... --core-sources F... --xcp-sources F...
      The files of docs/integration.md's table "Files to copy into an IDE project", parsed from
      the document (a path from the checkout's root, or a name beside the item before it), and
      nothing else, copied into a plain Makefile project with tests/target/blank_link.c as its
      main, built for the M4F by arm-none-eabi-gcc (-mcpu=cortex-m4 -mthumb -mfloat-abi=hard
      -mfpu=fpv4-sp-d16, newlib-nano, nosys): every row; then without the optional and the
      XCP rows and with -DEPS_WITH_XCP=0, an image without any XCP symbol. The rows' C sources
      must be the CMake lists given (SAT_LIB_SOURCES, EPS_CORE_SOURCES, EPS_XCP_SOURCES).
Each takes a few seconds on 2 cores. Exit 0 when every check holds, 1 with the first that does
not.
"""
import argparse
import json
import pathlib
import re
import shutil
import sys

from cmake_tree import XCP_RE, Failed, configure, fresh, main, run, targets

SKIP = 77
ARM = ("arm-none-eabi-gcc", "arm-none-eabi-nm", "arm-none-eabi-readelf")
COPY_SECTION = "## Files to copy into an IDE project"
M4F_PRESET = "cortex-m4f"


def m4f_flags(root: pathlib.Path) -> str:
    """SAT_ARM_CPU_FLAGS of the preset cortex-m4f (CMakePresets.json): the one place they are."""
    presets = json.loads((root / "CMakePresets.json").read_text())
    for p in presets["configurePresets"]:
        if p["name"] == M4F_PRESET:
            return p["cacheVariables"]["SAT_ARM_CPU_FLAGS"]
    raise Failed(f"CMakePresets.json has no preset {M4F_PRESET}")


def missing_flags(a) -> None:
    build = fresh(a.work) / "build"
    toolchain = a.root / "cmake" / "toolchains" / "arm-none-eabi.cmake"
    args = ["-S", a.root, "-G", a.generator, f"--toolchain={toolchain}"]
    r = configure(a.cmake, build, args, check=False)
    out = r.stdout + r.stderr
    if r.returncode == 0:
        raise Failed(f"configured without SAT_ARM_CPU_FLAGS:\n{out}")
    errors = re.findall(r"^CMake Error.*$", out, re.M)
    if len(errors) != 1 or "arm-none-eabi.cmake" not in errors[0]:
        raise Failed(f"not one error, the toolchain file's ({len(errors)}):\n{out}")
    if "SAT_ARM_CPU_FLAGS is not set" not in " ".join(out.split()):
        raise Failed(f"the error does not say that SAT_ARM_CPU_FLAGS is not set:\n{out}")
    for misleading in ("build program", "CMAKE_MAKE_PROGRAM", "CMAKE_C_COMPILER not set"):
        if misleading in out:
            raise Failed(f"a misleading follow-up ({misleading}):\n{out}")
    print("check_cross: without SAT_ARM_CPU_FLAGS: one error, the toolchain file's")
    configure(a.cmake, build, args + [f"-DSAT_ARM_CPU_FLAGS={m4f_flags(a.root)}",
                                      "-DSAT_BUILD_TESTS=OFF"])
    print("check_cross: the same tree then configures with SAT_ARM_CPU_FLAGS")


def install(a) -> None:
    work = fresh(a.work)
    build, prefix = work / "build", work / "prefix"
    configure(a.cmake, build, ["--preset", M4F_PRESET, "-DSAT_BUILD_TESTS=OFF"], cwd=a.root)
    exes = sorted(n for n, t in targets(build).items() if t == "EXECUTABLE")
    if exes:
        raise Failed(f"--preset {M4F_PRESET} -DSAT_BUILD_TESTS=OFF builds executables: {exes}")
    print(f"check_cross: --preset {M4F_PRESET} -DSAT_BUILD_TESTS=OFF: no executable")
    run([a.cmake, "--build", build])
    run([a.cmake, "--install", build, "--prefix", prefix])
    for f in ("lib/libsat.a", "lib/libeps_core.a", "include/sat/sat.h", "include/eps/eps_loop.h",
              "include/eps/eps_port.h", "lib/cmake/sat/satConfig.cmake",
              "lib/cmake/sat/satConfigVersion.cmake", "lib/cmake/sat/satTargets.cmake"):
        if not (prefix / f).is_file():
            raise Failed(f"the install has no {f}")
    for lib in ("libsat.a", "libeps_core.a"):
        attrs = run(["arm-none-eabi-readelf", "-A", prefix / "lib" / lib]).stdout
        if "Tag_CPU_name: \"7E-M\"" not in attrs or "Tag_ABI_VFP_args: VFP registers" not in attrs:
            raise Failed(f"{lib} is not for the M4F's hard-float ABI:\n{attrs[:600]}")
    print("check_cross: installed into a prefix: libsat.a, libeps_core.a (ARMv7E-M, hard float), "
          "the headers, the CMake package")
    consumer = work / "consumer"
    configure(a.cmake, consumer, [
        "-S", a.root / "examples" / "find_package", "-G", a.generator,
        f"--toolchain={a.root / 'cmake' / 'toolchains' / 'arm-none-eabi.cmake'}",
        f"-DSAT_ARM_CPU_FLAGS={m4f_flags(a.root)}", f"-DCMAKE_PREFIX_PATH={prefix}",
        "-DCMAKE_EXE_LINKER_FLAGS=--specs=nosys.specs"])
    run([a.cmake, "--build", consumer])
    if not (consumer / "sat_example").is_file():
        raise Failed("examples/find_package built no sat_example for the M4F")
    print("check_cross: examples/find_package against the prefix: sat_example linked for the M4F")


def copy_rows(root: pathlib.Path) -> list[tuple[str, list[str]]]:
    """(needed for, the items of the first column) of each row of the copy table."""
    doc = (root / "docs" / "integration.md").read_text(encoding="utf-8")
    if COPY_SECTION not in doc:
        raise Failed(f"docs/integration.md has no section {COPY_SECTION!r}")
    section = doc.split(COPY_SECTION, 1)[1].split("\n## ", 1)[0]
    rows = []
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 3 or cells[0] in ("copy", "---"):
            continue
        items, base = [], None
        for item in re.findall(r"`([^`]+)`", cells[0]):
            if "/" not in item:
                if base is None:
                    raise Failed(f"the copy table's item {item} has no folder before it")
                item = f"{base}/{item}"
            base = item.rstrip("/").rsplit("/", 1)[0] if not item.endswith("/") else item.rstrip("/")
            items.append(item)
        rows.append((cells[2], items))
    if not rows:
        raise Failed("the copy table of docs/integration.md has no rows")
    return rows


def expand(root: pathlib.Path, item: str) -> list[pathlib.Path]:
    """The checkout's files an item names: a glob, a file, or a folder (its files)."""
    if item.endswith("/"):
        files = sorted(p for p in (root / item).iterdir() if p.is_file())
    else:
        files = sorted(p for p in root.glob(item) if p.is_file())
    if not files:
        raise Failed(f"the copy table's {item} names no file of the checkout")
    return [f.relative_to(root) for f in files]


def makefile(sources: list[pathlib.Path], cflags: str) -> str:
    objs = " ".join(str(s.with_suffix(".o")) for s in sources)
    return f"""# A plain Makefile project of the files docs/integration.md says to copy (check_cross.py)
CC = arm-none-eabi-gcc
CPU = -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
CFLAGS = -std=c99 -O2 $(CPU) -ffunction-sections -fdata-sections -Werror -pedantic {cflags} \\
         -Ilib/include -Ifirmware/include -Ifirmware/port/blank $(DEFINES)
OBJS = {objs}

image.elf: $(OBJS)
\t$(CC) $(CPU) --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -o $@ $(OBJS)

%.o: %.c
\t$(CC) $(CFLAGS) -c $< -o $@
"""


def build_copy(a, name: str, files: list[pathlib.Path], defines: str) -> pathlib.Path:
    project = fresh(a.work / name)
    for f in files:
        (project / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(a.root / f, project / f)
    shutil.copy2(a.root / "tests" / "target" / "blank_link.c", project / "main.c")
    sources = [pathlib.Path("main.c")] + [f for f in files if f.suffix == ".c"]
    (project / "Makefile").write_text(makefile(sources, a.cflags), encoding="utf-8")
    run(["make", "-C", project, "-j2", f"DEFINES={defines}"])
    image = project / "image.elf"
    if not image.is_file():
        raise Failed(f"{name}: no image.elf")
    print(f"check_cross: {name}: {len(files)} files copied, {len(sources)} C files, image.elf "
          "linked for the M4F")
    return image


def copy(a) -> None:
    fresh(a.work)
    rows = copy_rows(a.root)
    files: dict[str, list[pathlib.Path]] = {}
    for kind, items in rows:
        files.setdefault(kind, []).extend(f for i in items for f in expand(a.root, i))
    build_copy(a, "every_row", [f for k in files for f in files[k]], "")
    if not {"both", "core", "optional", "XCP"} <= set(files):
        raise Failed(f"the copy table's 'needed for' are {sorted(files)}: want both, core, "
                     "optional and XCP")

    def c_files(*kinds):
        return {a.root / f for k in kinds for f in files[k] if f.suffix == ".c"}

    def same(what, doc, cmake):
        cmake = {pathlib.Path(p) for p in cmake}
        if doc != cmake:
            raise Failed(f"the copy table's {what} are not CMake's: only in the table "
                         f"{sorted(map(str, doc - cmake))}, only in CMake "
                         f"{sorted(map(str, cmake - doc))}")
    lib_c = {f for f in c_files("both", "optional") if "/lib/" in f.as_posix()}
    same("C files of lib/", lib_c, a.lib_sources)
    same("C files of the XCP row", c_files("XCP"), a.xcp_sources)
    core_c = {f for f in c_files("both", "core") if "/firmware/src/" in f.as_posix()}
    same("C files of the loop core", core_c | c_files("XCP"), a.core_sources)
    print("check_cross: the copy table's C files are SAT_LIB_SOURCES, EPS_CORE_SOURCES and "
          "EPS_XCP_SOURCES")
    image = build_copy(a, "without_xcp", files["both"] + files["core"], "-DEPS_WITH_XCP=0")
    found = [s for s in run(["arm-none-eabi-nm", image]).stdout.splitlines() if XCP_RE.search(s)]
    if found:
        raise Failed("without the XCP row the image still has XCP symbols: " + ", ".join(found))
    print("check_cross: without_xcp: no XCP symbol in the image")


def cli() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("check", choices=("missing-flags", "install", "copy"))
    ap.add_argument("--root", type=pathlib.Path, required=True)
    ap.add_argument("--work", type=pathlib.Path, required=True)
    ap.add_argument("--cmake", default="cmake")
    ap.add_argument("--generator", default="Ninja")
    ap.add_argument("--cflags", default="")
    ap.add_argument("--lib-sources", nargs="*", default=[])
    ap.add_argument("--core-sources", nargs="*", default=[])
    ap.add_argument("--xcp-sources", nargs="*", default=[])
    a = ap.parse_args()
    a.root = a.root.resolve()
    {"missing-flags": missing_flags, "install": install, "copy": copy}[a.check](a)


if __name__ == "__main__":
    missing = [t for t in ARM if shutil.which(t) is None]
    if missing:
        print(f"check_cross: skipped: {', '.join(missing)} not found (host_tools/setup --cross)")
        sys.exit(SKIP)
    sys.exit(main(cli))
