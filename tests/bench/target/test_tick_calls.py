"""The loop core's tick calls no run-time helper of the compiler (libgcc: 64-bit multiplies,
divisions, shifts) on any Cortex-M core, but one: on ARMv6-M (no divide instruction) the grid's
division after a stall (grid_periods, a tick at least 1.5 periods late). eps_loop.c is built
with the benchmark's flags for each core (those of the cross presets), and every call in its
disassembly is attributed to the function it comes from, inlined ones by their own name (the
line table of -g); eps_loop_init's divisions by the configuration are allowed (init)."""
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import bench_target as bt  # noqa: E402

# the functions of eps_loop.c that may call a helper, per core: the init, and on ARMv6-M the
# grid's division by the period after a stall
ALLOWED = {"cortex-m0plus": {"eps_loop_init_checked", "grid_periods"}}
INIT_ONLY = {"eps_loop_init_checked"}
CONTEXT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\(\):$")
CALL = re.compile(r"\bbl\s+[0-9a-f]+\s+<([A-Za-z_.$][A-Za-z0-9_.$]*)(?:[+-]0x[0-9a-f]+)?>")

pytestmark = pytest.mark.skipif(shutil.which(bt.GCC) is None, reason=f"needs {bt.GCC}")


def runtime_calls(core: str, tmp: pathlib.Path) -> dict[str, set[str]]:
    """function (inlined ones included) -> the libgcc helpers it calls, eps_loop.c on core."""
    obj = tmp / f"eps_loop_{core}.o"
    cmd = [bt.GCC, *bt.COMMON_FLAGS, *bt.CORES[core][0], "-g", "-c",
           str(bt.ROOT / "firmware/src/eps_loop.c"), "-o", str(obj)]
    cmd += [f"-I{bt.ROOT / d}" for d in bt.INCLUDES]
    subprocess.run(cmd, check=True)
    dis = subprocess.run([bt.TOOL + "objdump", "-d", "-l", "--no-show-raw-insn", str(obj)],
                         check=True, capture_output=True, text=True).stdout
    calls: dict[str, set[str]] = {}
    where = "?"
    for line in dis.splitlines():
        m = CONTEXT.match(line.strip())
        if m:
            where = m.group(1)
            continue
        m = CALL.search(line)
        if m and bt.runtime_kind(m.group(1)) == "libgcc":
            calls.setdefault(where, set()).add(m.group(1))
    return calls


@pytest.mark.parametrize("core", ["cortex-m0plus", "cortex-m3", "cortex-m4f", "cortex-m7"])
def test_no_libgcc_helper_in_the_tick(core, tmp_path):
    calls = runtime_calls(core, tmp_path)
    allowed = ALLOWED.get(core, INIT_ONLY)
    assert {f: v for f, v in calls.items() if f not in allowed} == {}
    if core == "cortex-m0plus":
        assert calls["grid_periods"] == {"__aeabi_uidiv"}


def test_the_check_sees_a_helper_call_where_there_is_one(tmp_path):
    """The control: eps_loop_init's divisions by the configured period are calls of
    __aeabi_uidiv on the Cortex-M0+, which has no divide instruction."""
    calls = runtime_calls("cortex-m0plus", tmp_path)
    assert "__aeabi_uidiv" in calls["eps_loop_init_checked"]
