"""Speed and footprint of lib/ and the firmware core on Cortex-M, measured in an emulator.

tests/bench/target/run [--cores LIST] [--build-dir DIR] [--out FILE] [--only speed|footprint]

Compiles lib/, the firmware core, the fake port and the harness bench_target.c for each core
with arm-none-eabi-gcc (the flags of CORES and COMMON_FLAGS below, those of the cross presets),
runs the image in unicorn (Thumb, M-class: UC_MODE_THUMB | UC_MODE_MCLASS) and counts the
instructions each measured function executes from its first instruction to its return,
callees included: sat_analytic_eval, sat_lut_model_eval and sat_tire_eval per model, the same
formula (13)-(14) in float and in double (alone, and as a drop-in with sat_analytic_eval's
interface), and eps_loop_tick through the fake port (a command tick and an idle one); the mean
over the slips -14..14 deg. The worst-case ticks (WORST_ROWS, measure_worst): 16 SAT_SLIP_CMD,
16 commits of 16 slots and the 40 ticks after, one commit, an equal commit, a ramping output,
CLOCK_FAULT, a table attach, each with 16 commands, with a per-function profile of the
activations on the M4F. It also measures the stack of every call (the stack painted
before each call, the lowest word written after it), estimates Cortex-M4 cycles from the
executed instruction mix (CYCLE_MODEL), and checks that every fixed-point output is the same
on every core and in a host build (bench_hash: every int16 slip of four sets). The footprint
part reports text/data/bss per object, per archive and of two minimal images, the external
symbols of libsat.a per target (tests/lib_checks/check_symbols.sh), the worst-case stack of
each eval and of the tick (also its deepest path through an activation, eps_params_switch)
from -fstack-usage and -fcallgraph-info=su (plus objdump for the precompiled helpers of libgcc
and newlib), and the sizes of the caller-owned structs.
Output: Markdown tables, with the goals and whether each is met. Needs arm-none-eabi-gcc with
newlib-nano, the Python package unicorn (host_tools' [test] extra) and, for the host
comparison, cc.
"""

from __future__ import annotations

import argparse
import collections
import pathlib
import platform
import re
import struct
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[3]
HERE = pathlib.Path(__file__).resolve().parent
GCC = "arm-none-eabi-gcc"
TOOL = "arm-none-eabi-"

COMMON_FLAGS = ["-std=c99", "-O2", "-mthumb", "-ffunction-sections", "-fdata-sections"]
# -g changes no code (it only adds the line table, for profiles)
DEBUG_FLAGS = ["-g"]
WARN_FLAGS = ["-Wall", "-Wextra", "-Wconversion", "-Wsign-conversion", "-Wshadow",
              "-Wstrict-prototypes", "-Wmissing-prototypes", "-Wundef", "-Wcast-align", "-Werror"]
INCLUDES = ["lib/include", "lib/src", "firmware/include", "firmware/port/fake"]

# name: (gcc flags, unicorn CPU model name, label)
CORES = {
    "cortex-m0plus": (["-mcpu=cortex-m0plus", "-mfloat-abi=soft"], "UC_CPU_ARM_CORTEX_M0",
                      "Cortex-M0+ (soft float)"),
    "cortex-m3": (["-mcpu=cortex-m3", "-mfloat-abi=soft"], "UC_CPU_ARM_CORTEX_M3",
                  "Cortex-M3 (soft float)"),
    "cortex-m4f": (["-mcpu=cortex-m4", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard"],
                   "UC_CPU_ARM_CORTEX_M4", "Cortex-M4F (FPv4-SP, hard float)"),
    "cortex-m7": (["-mcpu=cortex-m7", "-mfpu=fpv5-d16", "-mfloat-abi=hard"],
                  "UC_CPU_ARM_CORTEX_M7", "Cortex-M7 (FPv5-D16, hard float)"),
}
DEFAULT_CORES = ["cortex-m0plus", "cortex-m4f", "cortex-m7"]
CYCLE_CORE = "cortex-m4f"  # the core whose cycles are estimated

# unicorn 2.1.4's Cortex-M7 has no double-precision FPU: its double formula is not run
NO_DOUBLE = {"cortex-m7"}
SLIPS = list(range(-14000, 14001, 100))  # mdeg: -14..14 deg in 0.1 deg steps
FLASH, FLASH_SIZE = 0x00000000, 0x80000
RAM, RAM_SIZE = 0x20000000, 0x40000
RET = 0x0F000000  # the return address of every call from the script: emulation stops there
PAINT, PAINT_BYTES = 0xA5, 8192

CYCLE_MODEL = (
    "Cortex-M4 cycles are an estimate from the executed instructions (ARM Cortex-M4 TRM, "
    "ch. 3, zero-wait-state memory, no interrupts): 1 per instruction, except single loads "
    "and stores 2 (1 when they follow another single load or store and do not use its result "
    "as their address), LDRD/STRD 3, LDM/STM/PUSH/POP 1 + registers, MLA/MLS 2, other "
    "multiplies (MUL, UMULL, UMLAL, UMAAL, SMULL, SMLAL) 1, UDIV/SDIV 12 (the TRM's upper "
    "bound), VLDR/VSTR 2, VPUSH/VPOP/VLDM/VSTM 1 + words, VMLA/VFMA 3, VDIV/VSQRT 14, other "
    "FPU instructions 1 (2 for a VMOV of two core registers); IT 1 (not folded), and 1 for "
    "each instruction of its block whose condition fails (issued, not executed: unicorn does not "
    "report them, the estimate puts them back from the IT's mask, and they are no branch); "
    "every taken branch or other write of the PC adds a pipeline refill of P = 2 cycles "
    "(the TRM's 1..3).")
REFILL = 2

# the goals of this round (docs/performance.md, "Goals")
GOALS = {
    "analytic_m4_instr": 20,  # and below the float formula alone
    "tire_overhead": 5,
    "lut_ratio": 1.5,
    "tick_m4_cycles": 600,
    "commit16_ratio": 3.0,
    "m0_speedup": 10.0,  # against the float formula alone
    "lib_text": {"cortex-m4f": 4096, "cortex-m0plus": 5120},
    "xcp_text_m4": 4096,
    "eval_stack": 64,
    "tick_stack": 256,  # on every core
    "loop_bytes": 4096,
    "grip_m4_cycles": 2000,
    "grip_stack": 256,
}


def die(msg: str) -> None:
    print(f"bench_target: {msg}", file=sys.stderr)
    sys.exit(2)


def run(cmd: list[str], **kw) -> str:
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        die(f"{' '.join(cmd[:3])} ... failed:\n{r.stdout}{r.stderr}")
    return r.stdout


# --------------------------------------------------------------------------------------------
# build


def sources() -> dict[str, list[pathlib.Path]]:
    lib = sorted((ROOT / "lib/src").glob("*.c")) + sorted((ROOT / "lib/src/generated").glob("*.c"))
    fw = sorted((ROOT / "firmware/src").glob("*.c")) + sorted(
        (ROOT / "firmware/src/generated").glob("*.c"))
    return {"lib": lib, "eps": fw, "fake": [ROOT / "firmware/port/fake/eps_port_fake.c"],
            "harness": [HERE / "bench_target.c"]}


class Build:
    """The objects, archives and images of one core."""

    def __init__(self, core: str, out: pathlib.Path):
        self.core = core
        self.flags = COMMON_FLAGS + CORES[core][0]
        self.dir = out / core
        self.dir.mkdir(parents=True, exist_ok=True)
        self.objs: dict[str, list[pathlib.Path]] = {}
        self.cc_flags = self.flags + DEBUG_FLAGS + WARN_FLAGS + [f"-I{ROOT / i}" for i in INCLUDES]

    def compile(self, src: pathlib.Path, group: str, extra: list[str] | None = None,
                name: str | None = None) -> pathlib.Path:
        obj = self.dir / group / ((name or src.stem) + ".o")
        obj.parent.mkdir(parents=True, exist_ok=True)
        run([GCC, *self.cc_flags, *(extra or []), "-fstack-usage", "-fcallgraph-info=su",
             "-c", str(src), "-o", str(obj)], cwd=obj.parent)
        return obj

    def build(self) -> None:
        for group, srcs in sources().items():
            self.objs[group] = [self.compile(s, group) for s in srcs]
        for group in ("lib", "eps"):
            ar = self.archive(group)
            ar.unlink(missing_ok=True)
            run([TOOL + "ar", "rcs", str(ar), *map(str, self.objs[group])])
        # every object of the harness and the core kept: the script calls them by name
        self.bench_elf = self.link("bench", self.objs["harness"] + self.objs["fake"]
                                   + [self.archive("eps"), self.archive("lib")], gc=False)
        self.min_elf = {}
        for variant, extra in (("analytic", ["-DMIN_IMAGE_ANALYTIC"]), ("tire", [])):
            obj = self.compile(HERE / "min_image.c", "min", extra, f"min_image_{variant}")
            self.min_elf[variant] = self.link(f"min_{variant}", [obj, self.archive("lib")])

    def archive(self, group: str) -> pathlib.Path:
        return self.dir / f"lib{'sat' if group == 'lib' else 'eps_core'}.a"

    def link(self, name: str, inputs: list[pathlib.Path], gc: bool = True) -> pathlib.Path:
        elf = self.dir / f"{name}.elf"
        run([GCC, *self.flags, "-nostartfiles", "--specs=nano.specs", "-T",
             str(HERE / "cortex_m.ld"), *(["-Wl,--gc-sections"] if gc else []),
             f"-Wl,-Map={elf.with_suffix('.map')}", "-o", str(elf), *map(str, inputs)])
        return elf


# --------------------------------------------------------------------------------------------
# ELF: symbols, segments, disassembly


def symbols(elf: pathlib.Path) -> dict[str, tuple[int, int]]:
    """name -> (address, size), functions with the Thumb bit cleared; a global code symbol
    without a size (libgcc's assembly entries, e.g. __aeabi_uldivmod) has size 0."""
    out = {}
    for line in run([TOOL + "nm", "-S", "--defined-only", str(elf)]).splitlines():
        f = line.split()
        if len(f) == 4:
            addr, size = int(f[0], 16), int(f[1], 16)
            out[f[3]] = (addr & ~1 if f[2] in "tTwW" else addr, size)
        elif len(f) == 3 and f[1] in "TW":
            out.setdefault(f[2], (int(f[0], 16) & ~1, 0))
    return out


def load_segments(elf: pathlib.Path) -> list[tuple[int, bytes, int]]:
    data = elf.read_bytes()
    phoff, = struct.unpack_from("<I", data, 28)
    phentsize, phnum = struct.unpack_from("<HH", data, 42)
    segs = []
    for i in range(phnum):
        p_type, p_offset, p_vaddr, _, p_filesz, p_memsz, _, _ = struct.unpack_from(
            "<8I", data, phoff + i * phentsize)
        if p_type == 1:
            segs.append((p_vaddr, data[p_offset:p_offset + p_filesz], p_memsz))
    return segs


INSN = re.compile(r"^\s*([0-9a-f]+):\s+((?:[0-9a-f]{4}\s?){1,2})\s+(\S+)\s*(.*)$")


def disassemble(elf: pathlib.Path) -> dict[int, tuple[str, str, int]]:
    """address -> (mnemonic, operands, size in bytes) of every instruction of the image."""
    out = {}
    for line in run([TOOL + "objdump", "-d", str(elf)]).splitlines():
        m = INSN.match(line)
        if m:
            raw = m.group(2).split()
            size = 2 * len(raw) if all(len(w) == 4 for w in raw) else 4
            ops = m.group(4).split(";")[0].split("@")[0].strip()
            out[int(m.group(1), 16)] = (m.group(3), ops, size)
    return out


# --------------------------------------------------------------------------------------------
# instruction classes and the Cortex-M4 cycle model

CONDS = {"eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt",
         "gt", "le", "al"}
MULS = {"mul", "muls", "mla", "mls", "umull", "smull", "umlal", "smlal", "umaal", "smmul",
        "smmla", "smulbb", "smulbt", "smultb", "smultt", "smlabb", "smulwb", "smulwt"}
BRANCHES = {"b", "bl", "blx", "bx", "cbz", "cbnz", "tbb", "tbh"}


def base_mnemonic(mn: str) -> str:
    m = mn.split(".")[0]
    for known in (BRANCHES | MULS | {"udiv", "sdiv"}):
        if m == known:
            return m
    if len(m) > 2 and m[-2:] in CONDS and m not in ("bls", "bhs", "bcs", "bcc", "bvs", "bvc"):
        stem = m[:-2]
        if stem in ("b", "bx") or stem.startswith(("ld", "st", "mov", "add", "sub", "rsb", "orr",
                                                    "and", "eor", "bic", "mvn", "neg", "cmp",
                                                    "lsl", "lsr", "asr", "mul", "mla", "um",
                                                    "sm", "cmn", "tst", "adc", "sbc")):
            return stem
    if m[0] == "b" and m[1:] in CONDS:
        return "b"
    return m


def reg_count(ops: str) -> int:
    m = re.search(r"\{([^}]*)\}", ops)
    if not m:
        return 1
    n = 0
    for part in m.group(1).split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(b[1:]) - int(a[1:]) + 1
        elif part:
            n += 1
    return n


def classify(mn: str, ops: str) -> tuple[str, int]:
    """-> (class, cycles before a refill) for the cycle model."""
    b = base_mnemonic(mn)
    if b.startswith("v"):
        if b in ("vldr", "vstr"):
            return "ls", 2
        if b in ("vpush", "vpop", "vldmia", "vstmia", "vstmdb", "vldmdb"):
            words = reg_count(ops) * (2 if "{d" in ops else 1)
            return "ls", 1 + words
        if b in ("vmla", "vmls", "vnmla", "vnmls", "vfma", "vfms", "vfnma", "vfnms"):
            return "fp", 3
        if b in ("vdiv", "vsqrt"):
            return "fp", 14
        if b == "vmov" and ops.count("r") >= 2 and ("d" in ops.split(",")[-1] or ops.count(",") >= 3):
            return "fp", 2
        return "fp", 1
    if b in BRANCHES or (b[0] == "b" and b[1:] in CONDS):
        return "branch", 2 if b in ("tbb", "tbh") else 1
    if b in ("ldrd", "strd"):
        return "ls", 3
    if b in ("push", "pop") or b.startswith(("ldm", "stm")):
        return "ls", 1 + reg_count(ops)
    if b.startswith(("ldr", "str")):
        return "ls1", 2
    if b in ("mla", "mls"):
        return "mul", 2
    if b in MULS:
        return "mul", 1
    if b in ("udiv", "sdiv"):
        return "div", 12
    return "alu", 1


def load_dest_and_base(ops: str) -> tuple[str, str]:
    m = re.match(r"\s*(\w+),\s*\[(\w+)", ops)
    return (m.group(1), m.group(2)) if m else ("", "")


def expand_trace(insns: dict[int, tuple[str, str, int]],
                 trace: list[int]) -> list[tuple[int, bool]]:
    """The trace with the instructions of IT blocks whose condition failed put back, as
    (address, skipped): unicorn reports an IT instruction and the block's instructions that
    execute, not those that fail, which a Cortex-M still issues (one cycle each). The block of
    an IT is the next len(mnemonic) - 1 instructions in memory (IT: 1, ITTE: 3); insns maps an
    address to (mnemonic, operands, size) as disassemble() does."""
    out: list[tuple[int, bool]] = []
    i = 0
    n = len(trace)
    while i < n:
        addr = trace[i]
        mn, _ops, size = insns[addr]
        out.append((addr, False))
        i += 1
        b = mn.split(".")[0]
        if not (b.startswith("it") and set(b[2:]) <= {"t", "e"}):
            continue
        nxt = addr + size
        for _ in range(len(b) - 1):
            if i < n and trace[i] == nxt:
                out.append((nxt, False))
                i += 1
            else:
                out.append((nxt, True))
            nxt += insns[nxt][2]
    return out


# --------------------------------------------------------------------------------------------
# the emulator


# the C library's functions the library and the core may call (memset, memcpy: the struct
# zero-fills and copies); any other name with a leading "__" is the compiler's runtime (libgcc:
# the AEABI helpers, __udivmoddi4, __muldi3, ...), reserved to the implementation in C
C_LIBRARY = {"memset", "memcpy", "memmove", "memcmp"}


def runtime_kind(name: str) -> str:
    """'libgcc', 'libc' or '' (a function of the sources or the harness)."""
    if name.startswith("__"):
        return "libgcc"
    return "libc" if name in C_LIBRARY else ""


class Emu:
    def __init__(self, build: Build):
        import unicorn
        from unicorn import arm_const

        self.uc_mod, self.arm = unicorn, arm_const
        self.syms = symbols(build.bench_elf)
        self.insns = disassemble(build.bench_elf)
        # every function's start, those without a size included (an address belongs to the
        # last start at or below it)
        self.func_starts = sorted((a, n) for n, (a, _size) in self.syms.items()
                                  if a < FLASH + FLASH_SIZE and a in self.insns)
        uc = unicorn.Uc(unicorn.UC_ARCH_ARM, unicorn.UC_MODE_THUMB | unicorn.UC_MODE_MCLASS)
        uc.ctl_set_cpu_model(getattr(arm_const, CORES[build.core][1]))
        uc.mem_map(FLASH, FLASH_SIZE)
        uc.mem_map(RAM, RAM_SIZE)
        uc.mem_map(RET, 0x1000)
        for addr, blob, _ in load_segments(build.bench_elf):
            uc.mem_write(addr, blob)
        self.uc = uc
        self.sp_top = RAM + RAM_SIZE - 64
        self.trace: list[int] = []
        self.recording = False
        self.target = 0
        self.entry_sp = 0
        self.ret = -1
        self.hook = uc.hook_add(unicorn.UC_HOOK_CODE, self._hook)
        self.classes: dict[int, tuple[str, int, str, str, int]] = {}

    def _hook(self, uc, addr, size, _user):
        if self.recording:
            if addr == self.ret:
                self.recording = False
                return
            self.trace.append(addr)
            if addr == self.inner and self.inner_ret < 0:
                self.inner_ret = uc.reg_read(self.arm.UC_ARM_REG_LR) & ~1
                self.inner_start = len(self.trace) - 1
            elif addr == self.inner_ret:
                self.inner_n += len(self.trace) - 1 - self.inner_start
                self.inner_ret = -1
        elif addr == self.target and self.ret < 0:
            self.recording = True
            self.entry_sp = uc.reg_read(self.arm.UC_ARM_REG_SP)
            self.ret = uc.reg_read(self.arm.UC_ARM_REG_LR) & ~1
            self.trace.append(addr)

    def call(self, func: str, *args: int, target: str | None = None,
             inner: str | None = None) -> dict:
        """Calls func(args) and measures target (default func) inside it; inner: a function
        target calls, whose instructions (callees included) are counted apart."""
        uc, arm = self.uc, self.arm
        self.trace = []
        self.recording = False
        self.ret = -1
        self.target = self.syms[target or func][0]
        self.inner = self.syms[inner][0] if inner else -1
        self.inner_ret = -1
        self.inner_n = 0
        sp = self.sp_top
        uc.mem_write(sp - PAINT_BYTES, bytes([PAINT]) * PAINT_BYTES)
        for i, a in enumerate(args):
            uc.reg_write(arm.UC_ARM_REG_R0 + i, a & 0xFFFFFFFF)
        uc.reg_write(arm.UC_ARM_REG_SP, sp)
        uc.reg_write(arm.UC_ARM_REG_LR, RET | 1)
        uc.emu_start(self.syms[func][0] | 1, RET, count=5_000_000)
        if uc.reg_read(arm.UC_ARM_REG_PC) != RET:
            die(f"{func} did not return")
        if not self.trace:
            die(f"{target or func} was not called by {func}")
        if self.inner_ret == self.ret:  # inner was tail-called: it returned for target
            self.inner_n += len(self.trace) - self.inner_start
        painted = bytes(uc.mem_read(sp - PAINT_BYTES, PAINT_BYTES))
        untouched = (len(painted) - len(painted.lstrip(bytes([PAINT])))) // 4 * 4
        lowest = sp - PAINT_BYTES + untouched
        return {"trace": self.trace, "stack": self.entry_sp - lowest, "inner": self.inner_n,
                "r0": uc.reg_read(arm.UC_ARM_REG_R0)}

    def run_plain(self, func: str, *args: int) -> int:
        """Calls func(args) without the instruction hook (fast); returns r0."""
        uc, arm = self.uc, self.arm
        uc.hook_del(self.hook)
        try:
            for i, a in enumerate(args):
                uc.reg_write(arm.UC_ARM_REG_R0 + i, a & 0xFFFFFFFF)
            uc.reg_write(arm.UC_ARM_REG_SP, self.sp_top)
            uc.reg_write(arm.UC_ARM_REG_LR, RET | 1)
            uc.emu_start(self.syms[func][0] | 1, RET)
        finally:
            self.hook = uc.hook_add(self.uc_mod.UC_HOOK_CODE, self._hook)
            # the code translated without the hook would run without it
            uc.ctl_flush_tb()
        return uc.reg_read(arm.UC_ARM_REG_R0)

    def read_u32(self, name: str, offset: int = 0) -> int:
        return struct.unpack("<I", self.uc.mem_read(self.syms[name][0] + offset, 4))[0]

    def function_of(self, addr: int) -> str:
        lo, hi = 0, len(self.func_starts)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if self.func_starts[mid][0] <= addr:
                lo = mid
            else:
                hi = mid
        return self.func_starts[lo][1]

    def runtime_calls(self, trace: list[int]) -> set[str]:
        """The functions of the compiler's and the C library's runtime the trace executes."""
        return {f for f in {self.function_of(a) for a in set(trace)} if runtime_kind(f)}

    def expand(self, trace: list[int]) -> list[tuple[int, bool]]:
        return expand_trace(self.insns, trace)

    def it_skipped(self, trace: list[int]) -> int:
        """How many instructions of failed IT conditions the trace leaves out (expand)."""
        return sum(1 for _a, skipped in self.expand(trace) if skipped)

    def mix(self, trace: list[int], ret: int, per_func: dict | None = None) -> dict:
        """Instruction classes, taken branches and the Cortex-M4 cycle estimate of one trace;
        per_func: also adds each function's own instructions and cycles (callees apart) into
        it, name -> [instructions, cycles]."""
        counts = collections.Counter()
        cycles = 0
        prev_ls_dest = None
        full = self.expand(trace)
        for i, (addr, skipped) in enumerate(full):
            mn, ops, size = self.insns[addr]
            if skipped:
                # issued and not executed: one cycle, no pipeline refill, no load pairing
                counts["it_skipped"] += 1
                cycles += 1
                prev_ls_dest = None
                if per_func is not None:
                    f = per_func.setdefault(self.function_of(addr), [0, 0])
                    f[1] += 1
                continue
            cls, cyc = classify(mn, ops)
            nxt = full[i + 1][0] if i + 1 < len(full) else ret
            taken = nxt != addr + size
            if cls == "ls1":
                dest, base = load_dest_and_base(ops)
                if prev_ls_dest is not None and base != prev_ls_dest:
                    cyc = 1
                prev_ls_dest = dest if base_mnemonic(mn).startswith("ldr") else ""
                cls = "ls"
            else:
                prev_ls_dest = None
            if taken:
                cyc += REFILL
                counts["taken"] += 1
            counts[cls] += 1
            cycles += cyc
            if per_func is not None:
                f = per_func.setdefault(self.function_of(addr), [0, 0])
                f[0] += 1
                f[1] += cyc
        counts["cycles"] = cycles
        return counts


# --------------------------------------------------------------------------------------------
# speed


def measure_speed(build: Build) -> dict:
    emu = Emu(build)
    r = emu.call("bench_setup")
    if r["r0"] != 0:
        die(f"{build.core}: bench_setup failed ({r['r0']})")
    # the constants of the float and double formulas, as tests/bench/bench_eval.c derives them
    c_theta, theta_a, theta_b, k_t = struct.unpack(
        "<4i", emu.uc.mem_read(emu.syms["sat_builtin_params"][0], 16))  # set 0, VI-3
    ta, tb = theta_a * 1e-3, theta_b * 1e-3
    mt = k_t * 1e-4 * c_theta * 1e-3 * ta / 3.0
    consts = (ta, tb, mt, 1.0 / (ta * ta), 1.0 / ((tb - ta) * (tb - ta)))
    emu.uc.mem_write(emu.syms["bench_md"][0], struct.pack("<5d", *consts))
    emu.uc.mem_write(emu.syms["bench_mf"][0], struct.pack("<5f", *consts))
    with_double = build.core not in NO_DOUBLE
    cycle = build.core == CYCLE_CORE
    res: dict[str, dict] = {}
    outputs: dict[str, list[int]] = {}

    def record(key: str, result: dict, out: int | None = None):
        d = res.setdefault(key, {"n": [], "stack": 0, "mix": collections.Counter(), "inner": [],
                                 "n_it": [], "runtime": set()})
        if key.startswith("tick"):
            d["runtime"] |= emu.runtime_calls(result["trace"])
        d["n"].append(len(result["trace"]))
        d["n_it"].append(len(result["trace"]) + emu.it_skipped(result["trace"]))
        d["stack"] = max(d["stack"], result["stack"])
        if cycle:
            d["mix"] += emu.mix(result["trace"], -1)
        d["inner"].append(result["inner"])
        if out is not None:
            outputs.setdefault(key, []).append(out)

    for s in SLIPS:
        r = emu.call("bench_analytic", s, target="sat_analytic_eval")
        record("analytic", r, out=emu.read_u32("bench_sink"))
        record("float", emu.call("bench_float", s, target="bench_formula_float"))
        record("float_mNm", emu.call("bench_float_drop_in", s, target="bench_float_mNm"),
               out=emu.read_u32("bench_sink"))
        if with_double:
            record("double", emu.call("bench_double", s, target="bench_formula_double"))
            record("double_mNm", emu.call("bench_double_drop_in", s, target="bench_double_mNm"))
        for model in range(4):
            r = emu.call("bench_tire_eval", model, s, target="sat_tire_eval")
            record(f"tire{model}", r, out=emu.read_u32("bench_sink"))
            if model > 0:
                r = emu.call("bench_lut_eval", model, s, target="sat_lut_model_eval")
                record(f"lut{model}", r, out=emu.read_u32("bench_sink"))
    # the loop: settle (first tick sends SAT_STATUS; tracking starts at the first answer of 0)
    for _ in range(3):
        emu.call("bench_tick", 0, 1, 0, target="eps_loop_tick")
    for s in SLIPS:
        for with_cmd in (1, 0):
            r = emu.call("bench_tick", s, with_cmd, 0, target="eps_loop_tick",
                         inner="sat_tire_eval")
            frames = emu.read_u32("bench_tx_frames")
            if with_cmd and frames == 0:
                die(f"{build.core}: a command tick sent nothing")
            key = ("tick_cmd" if frames == 1 else "tick_cmd_status") if with_cmd else (
                "tick_idle" if frames == 0 else "tick_idle_status")
            record(key, r)
    # one command a tick whose output ramps: the commands alternate between sets 0 and 1
    # (the built-in VI-3 and RHS) over the sweep; the ticks whose answer is tracking all the
    # same (where the two sets' torques lie within one step of each other: near 0 and
    # theta_B) are left out, and most must ramp
    ramped = 0
    for i, s in enumerate(SLIPS):
        r = emu.call("bench_tick", s, 1, i & 1, target="eps_loop_tick", inner="sat_tire_eval")
        frames = emu.read_u32("bench_tx_frames")
        if frames == 0:
            die(f"{build.core}: a ramping command tick sent nothing")
        if frames == 1 and emu.run_plain("bench_info", INFO["tracking"]) == 0:
            record("tick_ramp", r)
            ramped += 1
    if 2 * ramped < len(SLIPS):
        die(f"{build.core}: {ramped} of {len(SLIPS)} command ticks alternating sets 0 and 1 ramp")
    measure_grip(emu, build, record)
    # every int16 slip of four sets, all models: the hash of the outputs (see bench_hash)
    hashes = [emu.run_plain("bench_hash", k) for k in range(4)]
    return {"res": res, "outputs": outputs, "hashes": hashes, "worst": measure_worst(emu, build)}


# the grip estimator's inputs: a manoeuvre of the plant (sat_tools.plant, its seeded noise),
# every GRIP_STRIDE-th sample through sat_grip_update and every GRIP_TICK_STRIDE-th as a
# SAT_VEHICLE_DYN / SAT_VEHICLE_STEER pair through eps_loop_tick (the other ticks of the
# 10 ms between two pairs idle, not measured)
GRIP_MANOEUVRE = "steer-ramp-mu0.6"
GRIP_STRIDE = 2
GRIP_TICK_STRIDE = 8
GRIP_TICKS_PER_SAMPLE = 10  # 10 ms samples, the 1 ms period
# sat_params_t's and sat_grip_config_t's fields in their order (lib/include/sat/)
PARAMS_FIELDS = ("c_theta_mNm_per_deg", "theta_a_mdeg", "theta_b_mdeg", "k_t_e4",
                 "contact_len_e4_m", "phi_e4", "r_n_N", "load_exp_theta_e4",
                 "load_exp_c_theta_e4", "relax_len_mm")
GRIP_CONFIG_FIELDS = ("mass_kg", "cog_to_front_mm", "cog_to_rear_mm", "yaw_inertia_kg_m2",
                      "track_mm", "cog_height_mm", "rear_stiffness_N_per_rad",
                      "warn_grip_used_e3", "conf_deficit_lo_e3", "conf_deficit_hi_e3")
GRIP_INPUT_FIELDS = ("speed_cmps", "yaw_rate_cdegps", "ay_mmps2", "ax_mmps2",
                     "road_wheel_angle_mdeg", "aligning_torque_dNm")


GRIP_PROFILE: dict[str, dict[str, tuple[float, float]]] = {}  # core -> function -> mean (n, cycles)


def grip_inputs() -> tuple[bytes, bytes, list[bytes]]:
    """The packed sat_params_t (the committed fitted set of the plant's tire), sat_grip_config_t
    (the catalogue's passenger car, the default settings) and sat_grip_input_t of every sample
    of GRIP_MANOEUVRE (seed 1)."""
    sys.path.insert(0, str(ROOT / "host_tools"))
    from sat_tools import resources
    from sat_tools.model.grip import grip_config
    from sat_tools.model.params import load_tire
    from sat_tools.model.vehicle import load_vehicle
    from sat_tools.plant import run as plant_run
    from sat_tools.plant.brush import PASSENGER
    from sat_tools.plant.manoeuvres import MANOEUVRES

    class Samples:
        def update(self, sample):
            return None

    tire = load_tire(resources.fitted_tire_file("plant_passenger")).params
    vehicle = load_vehicle(resources.vehicle_file("passenger"))
    cfg = grip_config(vehicle)
    result = plant_run.drive(MANOEUVRES[GRIP_MANOEUVRE], vehicle, PASSENGER, Samples(), 1)
    inputs = [struct.pack("<6i", *(s.to_input()[f] for f in GRIP_INPUT_FIELDS))
              for s in result.samples]
    return (struct.pack("<10i", *(getattr(tire, f) for f in PARAMS_FIELDS)),
            struct.pack("<10i", *(cfg[f] for f in GRIP_CONFIG_FIELDS)), inputs)


def measure_grip(emu: Emu, build: Build, record) -> None:
    """sat_grip_init once, sat_grip_update per sample, eps_loop_tick with a vehicle pair."""
    tire, cfg, inputs = grip_inputs()
    emu.uc.mem_write(emu.syms["bench_grip_tire"][0], tire)
    emu.uc.mem_write(emu.syms["bench_grip_cfg"][0], cfg)
    r = emu.call("bench_grip_setup", target="sat_grip_init")
    if r["r0"] != 0:
        die(f"{build.core}: bench_grip_setup failed ({r['r0']})")
    record("grip_init", r)
    prof: dict = {}  # the M4's own instructions and cycles per function over the updates
    for k, data in enumerate(inputs):
        emu.uc.mem_write(emu.syms["bench_grip_in"][0], data)
        if k % GRIP_STRIDE == 0:
            r = emu.call("bench_grip_update", target="sat_grip_update")
            record("grip_update", r, out=emu.read_u32("bench_sink"))
            if build.core == CYCLE_CORE:
                emu.mix(r["trace"], -1, prof)
        else:
            emu.run_plain("bench_grip_update")
    answered = emu.run_plain("bench_info", INFO["grips"])
    for k, data in enumerate(inputs):
        emu.uc.mem_write(emu.syms["bench_grip_in"][0], data)
        if k % GRIP_TICK_STRIDE == 0:
            record("tick_grip", emu.call("bench_grip_tick", target="eps_loop_tick",
                                         inner="sat_grip_update"))
        else:
            emu.run_plain("bench_grip_tick")
        for _ in range(GRIP_TICKS_PER_SAMPLE - 1):
            emu.run_plain("bench_step", PERIOD_US)
    # the worst: PER_TICK pairs in one tick (the default max_per_tick), consecutive samples
    for k in range(0, len(inputs) - PER_TICK, 4 * PER_TICK):
        for data in inputs[k:k + PER_TICK]:
            emu.uc.mem_write(emu.syms["bench_grip_in"][0], data)
            emu.run_plain("bench_grip_push")
        record("tick_grip16", emu.call("bench_step", PERIOD_US, target="eps_loop_tick"))
        if emu.read_u32("bench_tx_frames") < PER_TICK:
            die(f"{build.core}: a tick of {PER_TICK} pairs sent fewer SAT_GRIP")
        for _ in range(GRIP_TICKS_PER_SAMPLE - 1):
            emu.run_plain("bench_step", PERIOD_US)
    if prof:
        n = len(range(0, len(inputs), GRIP_STRIDE))
        GRIP_PROFILE[build.core] = {f: (v[0] / n, v[1] / n) for f, v in prof.items()}
    answered = emu.run_plain("bench_info", INFO["grips"]) - answered
    restarts = emu.run_plain("bench_info", INFO["grip_restarts"])
    batches = len(range(0, len(inputs) - PER_TICK, 4 * PER_TICK))
    if answered != len(inputs) + batches * PER_TICK or restarts != 0:
        die(f"{build.core}: {answered} SAT_GRIP for {len(inputs) + batches * PER_TICK} pairs, "
            f"{restarts} restarts")


# the worst-case ticks: 16 = the default answers per tick and kind (EPS_DEFAULT_MAX_PER_TICK)
PER_TICK = 16
PERIOD_US = 1000  # EPS_DEFAULT_PERIOD_US
OP_STAGE, OP_COMMIT = 0, 2
INFO = {"state": 0, "activations": 1, "tracking": 2, "cmds": 3, "acks": 4, "clock_faults": 5,
        "waiting": 6, "since_status": 7, "switch_errors": 8, "monitor_ticks": 9, "grips": 10,
        "grip_restarts": 11}
NORMAL, CLOCK_FAULT = 1, 3
AFTER_COMMITS = 40  # the ticks measured after the one with 16 commits


def bench_set(k: int) -> list[int]:
    """The values of parameter ids 1..7 of a valid set, k = 0..: VI-3 with C_theta, theta_A,
    R_N varied (no two k alike, none equal to a built-in set), so every commit rebuilds."""
    return [267000 + 1000 * (k + 1), 5000 + 10 * k, 13000, 11000, 2250, 7000, 27000 + 100 * k]


def measure_worst(emu: Emu, build: Build) -> dict:
    """The worst-case ticks (WORST_ROWS): each a list of measured ticks, each tick
    {"n": instructions, "stack": B, "init": instructions in sat_tire_init, "cycles": M4
    estimate (CYCLE_CORE only), "frames", "status": SAT_STATUS sent, "prof": per function}."""
    core = build.core
    cycle = core == CYCLE_CORE
    if emu.run_plain("bench_setup") != 0:
        die(f"{core}: bench_setup failed")
    info = lambda k: emu.run_plain("bench_info", INFO[k])  # noqa: E731
    since = [0]  # ticks since the last one that sent SAT_STATUS

    def tick(cmds: int = PER_TICK, sets: tuple[int, int] = (0, 0), params=(),
             advance: int = PERIOD_US, measure: bool = True, prof: bool = False) -> dict:
        for p in params:
            emu.run_plain("bench_push_param", *p)
        if cmds:
            emu.run_plain("bench_push_cmds", cmds, 0, *sets)
        d: dict = {}
        if measure:
            r = emu.call("bench_step", advance, target="eps_loop_tick", inner="sat_tire_init")
            d = {"n": len(r["trace"]), "stack": r["stack"], "init": r["inner"],
                 "runtime": emu.runtime_calls(r["trace"])}
            if cycle:
                per: dict | None = {} if prof else None
                d["cycles"] = emu.mix(r["trace"], -1, per)["cycles"]
                d["prof"] = per
        else:
            emu.run_plain("bench_step", advance)
        d["frames"] = emu.read_u32("bench_tx_frames")
        d["status"] = emu.read_u32("bench_tx_status")
        since[0] = 0 if d["status"] else since[0] + 1
        want = cmds + len(params) + d["status"]
        if d["frames"] != want:
            die(f"{core}: a worst-case tick sent {d['frames']} frames, not {want}")
        return d

    def stage(slot: int, values: list[int]) -> list[tuple[int, int, int, int]]:
        return [(slot, OP_STAGE, pid, v) for pid, v in enumerate(values, start=1)]

    def commit(slot: int) -> tuple[int, int, int, int]:
        return (slot, OP_COMMIT, 0, 0)

    def expect(what: str, value: int, case: str) -> None:
        if info(what) != value:
            die(f"{core}: {case}: {what} is {info(what)}, not {value}")

    out: dict[str, list[dict]] = {}
    builds: list[dict] = []  # background activation: the eps_loop_background calls that built

    def settle() -> None:
        # NORMAL, tracking the answers of 16 commands, the tick after a SAT_STATUS
        for _ in range(2000):
            tick(measure=False)
            if info("tracking") and since[0] == 0:
                break
        else:
            die(f"{core}: the loop does not settle into tracking")
        expect("state", NORMAL, "settle")

    def background() -> None:
        # the integrator's background loop between two ticks: measured when it builds
        r = emu.call("bench_background", target="eps_loop_background", inner="sat_tire_init")
        if r["r0"]:
            d = {"n": len(r["trace"]), "stack": r["stack"], "init": r["inner"],
                 "runtime": emu.runtime_calls(r["trace"])}
            if cycle:
                d["cycles"] = emu.mix(r["trace"], -1)["cycles"]
            builds.append(d)

    def activations(prefix: str, bg: bool) -> None:
        # (b) 16 commits of 16 slots, sets unlike the active ones, then 40 ticks: none
        # activated at the end of the commits' tick, then one per tick, oldest first
        # (docs/protocol.md, note 12); every tick answers 16 commands. With bg the background
        # runs between every two ticks.
        def t(**kw) -> dict:
            d = tick(**kw)
            if bg:
                background()
            return d

        staged = [p for slot in range(16) for p in stage(slot, bench_set(slot + (20 if bg else 0)))]
        for i in range(0, len(staged), PER_TICK):
            t(params=staged[i:i + PER_TICK], measure=False)
        act = info("activations")
        seq = [t(params=[commit(slot) for slot in range(16)], prof=True)]
        expect("waiting", 16, "16 commits")
        seq += [t(prof=True) for _ in range(AFTER_COMMITS)]
        expect("activations", act + 16, "16 commits")
        expect("waiting", 0, "16 commits")
        out[prefix + "commit16"] = seq
        # (c) one commit (slot 2, a set it does not hold) and (c') one of the active set (slot
        # 0: rebuilds nothing); with bg, (c) is the tick that hands it over and the next
        t(params=stage(2, bench_set(16 + (20 if bg else 0))), measure=False)
        act = info("activations")
        out[prefix + "commit1"] = [t(params=[commit(2)], prof=True)]
        if bg:
            out[prefix + "commit1"].append(t(prof=True))
        expect("activations", act + 1, "one commit")
        out[prefix + "commit_same"] = [t(params=[commit(0)])]
        expect("activations", act + 1, "a commit of the active set")
        # (f) a measured table attached to slot 0 (the one the commands use), active at the
        # end of the next tick (with bg: from the start of the one after it)
        if emu.run_plain("bench_attach", 0) != 0:
            die(f"{core}: bench_attach refused the example table")
        out[prefix + "attach"] = [t(prof=True)]
        if bg:
            out[prefix + "attach"].append(t(prof=True))
        expect("activations", act + 2, "an attach")

    settle()
    # (a) the reference: 16 SAT_SLIP_CMD, tracking
    out["cmd16"] = [tick() for _ in range(5)]
    # (d) the output ramps: the commands alternate between sets 0 and 1 (the built-in VI-3 and
    # RHS, 88 and 176 N·m apart at the last slip), so every answer ends tracking (note 18) and
    # the output does not reach the target in these ticks
    out["ramp"] = []
    for _ in range(10):
        out["ramp"].append(tick(sets=(0, 1)))
        expect("tracking", 0, "alternating sets")
    activations("", False)
    # (a') 16 SAT_SLIP_CMD and SAT_STATUS
    while since[0] < 99:
        tick(measure=False)
    out["cmd16_status"] = [tick()]
    if not out["cmd16_status"][0]["status"]:
        die(f"{core}: no SAT_STATUS where due")
    # (e) CLOCK_FAULT: the clock stopped; the N-th tick that finds it so enters the state,
    # then the ticks in it (by tick count), up to the one that sends SAT_STATUS by tick count
    n = info("monitor_ticks")
    for _ in range(n - 1):
        tick(advance=0, measure=False)
    faults = info("clock_faults")
    cf = [tick(advance=0)]
    expect("clock_faults", faults + 1, "stopped clock")
    expect("state", CLOCK_FAULT, "stopped clock")
    cf += [tick(advance=0) for _ in range(4)]
    while info("since_status") < 99:
        tick(advance=0, measure=False)
    cf.append(tick(advance=0))
    if not cf[-1]["status"]:
        die(f"{core}: no SAT_STATUS by tick count in CLOCK_FAULT")
    expect("state", CLOCK_FAULT, "stopped clock")
    out["clock_fault"] = cf
    expect("switch_errors", 0, "the worst-case ticks")
    # background activation: the loop again from its start, eps_loop_background() between
    # every two ticks; no tick of it may run sat_tire_init
    if emu.run_plain("bench_setup_background") != 0:
        die(f"{core}: bench_setup_background failed")
    since[0] = 0
    settle()
    activations("bg_", True)
    for key in ("bg_commit16", "bg_commit1", "bg_attach"):
        if any(t["init"] for t in out[key]):
            die(f"{core}: a tick with background activation ran sat_tire_init")
    if len(builds) != 18:
        die(f"{core}: {len(builds)} background builds, not 18")
    out["bg_build"] = builds
    expect("switch_errors", 0, "background activation")
    return out


def mean(v: list[int]) -> float:
    return sum(v) / len(v) if v else 0.0


# --------------------------------------------------------------------------------------------
# footprint


def sizes_of(files: list[pathlib.Path]) -> list[tuple[str, int, int, int]]:
    out = []
    for line in run([TOOL + "size", *map(str, files)]).splitlines()[1:]:
        f = line.split()
        out.append((pathlib.Path(f[5]).name, int(f[0]), int(f[1]), int(f[2])))
    return out


def rodata_of(obj: pathlib.Path) -> int:
    n = 0
    for line in run([TOOL + "size", "-A", str(obj)]).splitlines():
        f = line.split()
        if len(f) >= 2 and f[0].startswith(".rodata") and f[1].isdigit():
            n += int(f[1])
    return n


STRUCTS = ["sat_analytic_t", "sat_lut_model_t", "sat_tire_t", "sat_torque_t", "sat_params_t",
           "eps_param_slot_t", "eps_params_t", "eps_config_t", "eps_stats_t", "eps_loop_t",
           "eps_fake_port_t"]


def struct_sizes(build: Build) -> dict[str, int]:
    src = build.dir / "struct_sizes.c"
    src.write_text("#include \"sat/sat.h\"\n#include \"eps/eps_loop.h\"\n#include \"eps_port_fake.h\"\n"
                   + "".join(f"unsigned char sizeof_{s}[sizeof({s})];\n" for s in STRUCTS))
    obj = build.dir / "struct_sizes.o"
    run([GCC, *build.flags, *[f"-I{ROOT / i}" for i in INCLUDES], "-fcommon", "-c", str(src),
         "-o", str(obj)])
    out = {}
    for line in run([TOOL + "nm", "-S", str(obj)]).splitlines():
        f = line.split()
        if len(f) == 4 and f[3].startswith("sizeof_"):
            out[f[3][len("sizeof_"):]] = int(f[1], 16)
    return out


CI_NODE = re.compile(r'node: \{ title: "([^"]+)" label: "[^"\\]*(?:\\n[^"\\]*)*?\\n(\d+) bytes')
CI_EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')


def call_graph(build: Build) -> tuple[dict[str, int], dict[str, set[str]]]:
    frames: dict[str, int] = {}
    edges: dict[str, set[str]] = collections.defaultdict(set)
    for ci in build.dir.glob("*/*.ci"):
        if ci.parent.name in ("min", "harness"):
            continue
        text = ci.read_text()
        for m in CI_NODE.finditer(text):
            frames[short(m.group(1))] = int(m.group(2))
        for m in CI_EDGE.finditer(text):
            edges[short(m.group(1))].add(short(m.group(2)))
    # precompiled helpers (libgcc, newlib) reached from lib/ and the core: objdump
    dis = run([TOOL + "objdump", "-d", str(build.bench_elf)])
    helper_frames, helper_edges = objdump_frames(dis)
    build.tail_only = tail_calls(dis)
    # -fstack-usage leaves out the words a function spills its by-value arguments from the
    # registers to (the `sub sp` before its push: 8 B of sat_lut_model_init's sat_ratio_t
    # arguments): the larger of the two counts
    for fn in frames:
        frames[fn] = max(frames[fn], helper_frames.get(fn, 0))
    pending = [t for s in list(edges.values()) for t in s if t not in frames]
    while pending:
        t = pending.pop()
        if t in frames or t == "__indirect_call":
            continue
        frames[t] = helper_frames.get(t, 0)
        for c in helper_edges.get(t, ()):
            edges[t].add(c)
            pending.append(c)
    return frames, edges


def short(title: str) -> str:
    return title.rsplit(":", 1)[-1]


def objdump_frames(dis: str) -> tuple[dict[str, int], dict[str, set[str]]]:
    """Stack bytes of each function of a disassembly (every push, vpush and sub sp added up:
    an upper bound) and the functions it calls or tail-calls by name."""
    frames: dict[str, int] = {}
    calls: dict[str, set[str]] = collections.defaultdict(set)
    fn = None
    for line in dis.splitlines():
        m = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
        if m:
            fn = m.group(1)
            frames[fn] = 0
            continue
        m = INSN.match(line)
        if not m or fn is None:
            continue
        mn, ops = m.group(3), m.group(4)
        b = mn.split(".")[0]
        if b in ("push", "stmdb") and (b == "push" or ops.startswith("sp!")):
            frames[fn] += 4 * reg_count(ops)
        elif b == "vpush":
            frames[fn] += 4 * reg_count(ops) * (2 if "{d" in ops else 1)
        elif b in ("sub", "subw") and ops.startswith("sp, sp, #") or (b == "sub" and ops.startswith("sp, #")):
            frames[fn] += int(ops.split("#")[1].split()[0], 0)
        t = re.search(r"<([^>+]+)>", ops)
        if t and (b in ("bl", "blx") or (b.startswith("b") and t.group(1) != fn)):
            calls[fn].add(t.group(1))
    return frames, calls


def tail_calls(dis: str) -> set[tuple[str, str]]:
    """(caller, callee) pairs of the image that are only ever tail calls (a branch, no link):
    the caller's frame is gone when the callee runs."""
    linked: set[tuple[str, str]] = set()
    branched: set[tuple[str, str]] = set()
    fn = None
    for line in dis.splitlines():
        m = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
        if m:
            fn = m.group(1)
            continue
        m = INSN.match(line)
        if not m or fn is None:
            continue
        b = m.group(3).split(".")[0]
        t = re.search(r"<([^>+]+)>", m.group(4))
        if not t or t.group(1) == fn:
            continue
        if b in ("bl", "blx"):
            linked.add((fn, t.group(1)))
        elif b[0] == "b" and (b == "b" or b[1:] in CONDS):
            branched.add((fn, t.group(1)))
    return branched - linked


def worst_stack(frames: dict[str, int], edges: dict[str, set[str]], root: str,
                indirect: set[str], tail_only: set[tuple[str, str]],
                via: str | None = None) -> tuple[int, list[str]]:
    """The deepest path from root (via: only the paths through that function; (0, []) if
    none)."""
    memo: dict[str, tuple[int, list[str]]] = {}
    if via is not None:
        below, path_below = worst_stack(frames, edges, via, indirect, tail_only)

    def go(fn: str, path: tuple[str, ...]) -> tuple[int, list[str]]:
        if fn in path:
            die(f"recursion in the call graph: {' -> '.join(path + (fn,))}")
        if fn in memo:
            return memo[fn]
        own = frames.get(fn, 0)
        if via is not None and fn == via:
            memo[fn] = (below, path_below)
            return memo[fn]
        best = (own, [fn]) if via is None else (0, [])
        for c in edges.get(fn, ()):
            # the port's functions are the loop's only indirect calls; the fake port's own
            # (its on_tx hook) is not set in the benchmark
            targets = {c}
            if c == "__indirect_call":
                targets = set() if fn.startswith("fake_") else indirect
            for cc in targets:
                d, p = go(cc, path + (fn,))
                if not p:
                    continue  # no path through via
                # a tail call runs in the caller's place, the others below its frame
                depth = d if (fn, cc) in tail_only else own + d
                if depth > best[0]:
                    best = (depth, [fn] + p)
        memo[fn] = best
        return memo[fn]

    return go(root, ())


# --------------------------------------------------------------------------------------------
# report


def fmt(x: float, nd: int = 1) -> str:
    return f"{x:,.{nd}f}" if nd else f"{x:,.0f}"


def met(ok: bool) -> str:
    return "met" if ok else "NOT met"


ROWS = [
    ("analytic", "`sat_analytic_eval` (fixed point)"),
    ("float", "same formula, `float` (deg in, N·m out)"),
    ("float_mNm", "same formula, `float`, as a drop-in (int32 mdeg in, rounded mN·m out)"),
    ("double", "same formula, `double` (deg in, N·m out)"),
    ("double_mNm", "same formula, `double`, as a drop-in"),
    ("lut1", "`sat_lut_model_eval` model 1 (table of (2))"),
    ("lut2", "`sat_lut_model_eval` model 2 (table of (3)-(5))"),
    ("lut3", "`sat_lut_model_eval` model 3 (measured table)"),
    ("tire0", "`sat_tire_eval` model 0 (analytic)"),
    ("tire1", "`sat_tire_eval` model 1 (table, (2))"),
    ("tire2", "`sat_tire_eval` model 2 (table, (3)-(5))"),
    ("tire3", "`sat_tire_eval` model 3 (measured table)"),
    ("tick_cmd", "`eps_loop_tick`, 1 SAT_SLIP_CMD in, 1 SAT_TORQUE out"),
    ("tick_ramp", "`eps_loop_tick`, 1 SAT_SLIP_CMD in, 1 SAT_TORQUE out, the output ramping "
                  "(sets 0 and 1 alternating: the ticks of the sweep that ramp)"),
    ("tick_idle", "`eps_loop_tick`, idle (nothing in, nothing out)"),
    ("tick_cmd_status", "`eps_loop_tick`, command tick that also sends SAT_STATUS"),
    ("tick_idle_status", "`eps_loop_tick`, idle tick that sends SAT_STATUS"),
    ("grip_init", "`sat_grip_init` (the fitted set of the plant's tire, the passenger car)"),
    ("grip_update", f"`sat_grip_update`, one 10 ms sample ({GRIP_MANOEUVRE}, every "
                    f"{GRIP_STRIDE}nd sample)"),
    ("tick_grip", "`eps_loop_tick`, a SAT_VEHICLE_DYN + SAT_VEHICLE_STEER pair in, 1 SAT_GRIP out"),
    ("tick_grip16", f"`eps_loop_tick`, {PER_TICK} pairs in, {PER_TICK} SAT_GRIP out (the default "
                    "max_per_tick: the worst tick of the estimator)"),
]


WORST_ROWS = [
    ("cmd16", "(a) 16 SAT_SLIP_CMD in, 16 SAT_TORQUE out, tracking (the reference)"),
    ("cmd16_status", "(a') the same and SAT_STATUS"),
    ("commit16", f"(b) 16 SAT_PARAM_WRITE commits of slots 0..15 (new sets) and 16 SAT_SLIP_CMD, "
                 f"and each of the {AFTER_COMMITS} ticks after it (16 SAT_SLIP_CMD each): the "
                 "worst of the 41"),
    ("commit1", "(c) 1 commit (slot 2, a new set) and 16 SAT_SLIP_CMD"),
    ("commit_same", "(c') 1 commit of the active set (slot 0: rebuilds nothing) and 16 "
                    "SAT_SLIP_CMD"),
    ("ramp", "(d) 16 SAT_SLIP_CMD alternating between sets 0 and 1 (tracking ends at every "
             "answer, the output ramps): the worst of 10"),
    ("clock_fault", "(e) CLOCK_FAULT, 16 SAT_SLIP_CMD, clock stopped: the tick that enters it "
                    "(the N-th stopped one), 4 after it, and the one that sends SAT_STATUS by "
                    "tick count: the worst"),
    ("attach", "(f) the activation of a measured table attached to slot 0 "
               "(`eps_params_attach`, `sat_lut_measured_example`) and 16 SAT_SLIP_CMD"),
    ("bg_commit16", "(b-bg) (b) with background activation (`eps_loop_background()` between "
                    "every two ticks): the worst of the 41"),
    ("bg_commit1", "(c-bg) (c) with background activation: the tick that hands the set over "
                   "and the next one, which makes it active: the worst"),
    ("bg_commit_same", "(c'-bg) (c') with background activation"),
    ("bg_attach", "(f-bg) (f) with background activation: the hand-over tick and the next: the "
                  "worst"),
]
CLOCK_MHZ = 100


# the worst-case cases whose ticks run an activation (sat_tire_init) in the tick
ACTIVATING = ("commit16", "commit1", "attach")


def tick_runtime(sp: dict) -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    """The runtime functions (runtime_kind) one core's ticks execute: (the ticks that run no
    activation, those that do), each case key -> names; every tick of the speed and
    worst-case measurements."""
    plain = {k: set(v["runtime"]) for k, v in sp["res"].items() if k.startswith("tick")}
    active: dict[str, set[str]] = {}
    for key, ticks in sp["worst"].items():
        if key == "bg_build":
            continue
        names = set().union(*(t["runtime"] for t in ticks))
        (active if key in ACTIVATING else plain)[key] = names
    return plain, active


# the speed table's ticks by a short name (the worst-case ones by their letter)
TICK_NAMES = {"tick_cmd": "a command tick, tracking", "tick_ramp": "a command tick, ramping",
              "tick_idle": "an idle tick", "tick_cmd_status": "a command tick with SAT_STATUS",
              "tick_idle_status": "an idle tick with SAT_STATUS",
              "tick_grip": "a tick with a grip pair", "tick_grip16": "a tick with 16 grip pairs"}


def case_name(key: str) -> str:
    worst = dict(WORST_ROWS)
    if key in worst:
        return worst[key].split(" ", 1)[0]
    return TICK_NAMES.get(key, key)


def runtime_text(names: set[str]) -> str:
    gcc = sorted(n for n in names if runtime_kind(n) == "libgcc")
    libc = sorted(n for n in names if runtime_kind(n) == "libc")
    parts = []
    if gcc:
        parts.append("libgcc " + ", ".join(f"`{n}`" for n in gcc))
    if libc:
        parts.append("C library " + ", ".join(f"`{n}`" for n in libc))
    return "; ".join(parts) if parts else "none"


def libgcc_of(cases: dict[str, set[str]]) -> set[str]:
    return {n for v in cases.values() for n in v if runtime_kind(n) == "libgcc"}


def worst_of(ticks: list[dict], cycle: bool) -> dict:
    return max(ticks, key=lambda t: (t["cycles"], t["n"]) if cycle else (t["n"], 0))


def report_worst(cores: list[str], speed: dict[str, dict], lines: list[str]) -> None:
    lines.append("## Worst-case ticks")
    lines.append("")
    lines.append(f"`eps_loop_tick` through the fake port at the defaults ({PER_TICK} answers per "
                 "tick and kind, 1 ms period, no measured table attached at init), instructions "
                 "from its first instruction to its return (callees included), as above; the "
                 "commands are model 0 on set 0 unless said, left slips -14 deg + k x 1.75 deg "
                 "(k = 0..15), the right ones negated. Stack: measured as above (the largest of "
                 "the case's ticks); init: instructions inside `sat_tire_init`. A case of "
                 "several ticks shows the tick with the most M4 cycles (on the other cores the "
                 "one with the most instructions); no tick of (a), (b), (c), (d), (f) sends "
                 "SAT_STATUS.")
    lines.append("")
    hdr, sep = "| tick |", "|---|"
    for c in cores:
        hdr += f" {CORES[c][2]}: instructions (of it init) | stack B |"
        sep += "---|---|"
        if c == CYCLE_CORE:
            hdr += f" M4 cycles (estimate) | µs at {CLOCK_MHZ} MHz |"
            sep += "---|---|"
    lines += [hdr, sep]
    for key, label in WORST_ROWS:
        row = f"| {label} |"
        for c in cores:
            ticks = speed[c]["worst"][key]
            w = worst_of(ticks, c == CYCLE_CORE)
            row += f" {w['n']:,} ({w['init']:,}) | {max(t['stack'] for t in ticks)} |"
            if c == CYCLE_CORE:
                row += f" {w['cycles']:,} | {w['cycles'] / CLOCK_MHZ:.1f} |"
        lines.append(row)
    row = ("| `eps_loop_background()`, a call that builds (outside the ticks; the 18 of (b-bg), "
           "(c-bg), (f-bg)): the worst |")
    for c in cores:
        b = speed[c]["worst"]["bg_build"]
        w = worst_of(b, c == CYCLE_CORE)
        row += f" {w['n']:,} ({w['init']:,}) | {max(t['stack'] for t in b)} |"
        if c == CYCLE_CORE:
            row += f" {w['cycles']:,} | {w['cycles'] / CLOCK_MHZ:.1f} |"
    lines.append(row)
    lines.append("")
    for c in cores:
        cyc = c == CYCLE_CORE
        w = speed[c]["worst"]
        ref = worst_of(w["cmd16"], cyc)
        seq = w["commit16"]
        i = seq.index(worst_of(seq, cyc))
        per = ", ".join(f"{t['n']:,}" for t in seq[:17])
        line = (f"{CORES[c][2]}: (b) tick by tick, instructions, the commit tick first: {per}, "
                f"then {min(t['n'] for t in seq[17:]):,}..{max(t['n'] for t in seq[17:]):,}; "
                f"the worst is tick {i} ({'the commit tick' if i == 0 else 'after the commits'}"
                f"), {seq[i]['n'] / ref['n']:.2f} x (a) in instructions")
        if cyc:
            line += f", {seq[i]['cycles'] / ref['cycles']:.2f} x in M4 cycles"
        lines.append(line + ".")
    lines.append("")
    lines.append("Functions of the compiler's runtime (libgcc) and the C library executed in the "
                 "ticks (every tick measured above and in the speed table, per case; "
                 "`eps_loop_background()` apart):")
    lines.append("")
    for c in cores:
        plain, active = tick_runtime(speed[c])
        cases = {**plain, **active}
        text = "; ".join(f"{case_name(k)}: {runtime_text(v)}" for k, v in cases.items() if v)
        none = [k for k, v in cases.items() if not v]
        bg = set().union(*(t["runtime"] for t in speed[c]["worst"]["bg_build"]))
        others = f"; none in the other {len(none)} cases" if text else ""
        lines.append(f"- {CORES[c][2]}: {text or 'none in any tick'}{others}; "
                     f"`eps_loop_background()` building: {runtime_text(bg)}.")
    lines.append("")
    if CYCLE_CORE in cores:
        w = speed[CYCLE_CORE]["worst"]
        for key, what in (("commit16", "the worst tick of (b)"), ("commit1", "(c)"),
                          ("attach", "(f)")):
            t = worst_of(w[key], True)
            prof = sorted(t["prof"].items(), key=lambda kv: -kv[1][1])
            top = ", ".join(f"`{f}` {n:,} / {cy:,}" for f, (n, cy) in prof[:8])
            lines.append(f"{CORES[CYCLE_CORE][2]}, {what}: own instructions / M4 cycles per "
                         f"function (callees apart), the largest: {top}.")
        lines.append("")


def report_speed(cores: list[str], speed: dict[str, dict], lines: list[str],
                 host: list[int] | None) -> dict:
    import unicorn

    lines.append("## Speed on emulated Cortex-M cores")
    lines.append("")
    lines.append(f"unicorn {unicorn.__version__}, `UC_MODE_THUMB | UC_MODE_MCLASS`, CPU models "
                 + ", ".join(f"{c}: {CORES[c][1]}" for c in cores)
                 + f"; {compiler()} `{' '.join(COMMON_FLAGS)}` plus per core: "
                 + "; ".join(f"{c} `{' '.join(CORES[c][0])}`" for c in cores)
                 + f". Instructions executed per call, from the function's first instruction to "
                 f"its return (callees included), mean over the slips -14..14 deg in 0.1 deg steps "
                 f"({len(SLIPS)} slips; the tick: one command per slip, model 0 on both wheels, "
                 "then one idle tick, state NORMAL, tracking); in brackets min-max. Stack: bytes "
                 "below the caller's stack pointer written during the call, the largest over "
                 "the calls (the stack painted before each call).")
    lines.append("")
    hdr = "| function |"
    sep = "|---|"
    for c in cores:
        # every core's count also with the instructions of failed IT conditions (ARMv6-M has no
        # IT: the same there)
        hdr += f" {CORES[c][2]}: instructions | stack B | with those of failed IT conditions |"
        sep += "---|---|---|"
        if c == CYCLE_CORE:
            hdr += " M4 loads+stores / mul / div / taken branches | M4 cycles (estimate) |"
            sep += "---|---|"
    lines += [hdr, sep]
    for key, label in ROWS:
        if not any(key in speed[c]["res"] for c in cores):
            continue
        row = f"| {label} |"
        for c in cores:
            d = speed[c]["res"].get(key)
            if d is None:
                row += " - | - | - |" + (" - | - |" if c == CYCLE_CORE else "")
                continue
            row += (f" {fmt(mean(d['n']))} ({min(d['n'])}-{max(d['n'])}) | {d['stack']} |"
                    f" {fmt(mean(d['n_it']))} |")
            if c == CYCLE_CORE:
                k = len(d["n"])
                mx = d["mix"]
                row += (f" {mx['ls'] / k:.1f} / {mx['mul'] / k:.1f} / {mx['div'] / k:.1f} / "
                        f"{mx['taken'] / k:.1f} | {fmt(mx['cycles'] / k)} |")
        lines.append(row)
    lines.append("")
    lines.append(CYCLE_MODEL)
    lines.append("")
    for c in cores:
        if c in GRIP_PROFILE:
            prof = sorted(GRIP_PROFILE[c].items(), key=lambda kv: -kv[1][1])
            top = ", ".join(f"`{f}` {n:,.0f} / {cy:,.0f}" for f, (n, cy) in prof[:10])
            lines.append(f"{CORES[c][2]}, `sat_grip_update`: own instructions / M4 cycles per "
                         f"function (callees apart), mean per sample, the largest: {top}.")
            lines.append("")
    # bit-exactness across cores
    outs = [speed[c]["outputs"] for c in cores]
    hashes = [speed[c]["hashes"] for c in cores]
    same = all(o == outs[0] for o in outs[1:]) and all(h == hashes[0] for h in hashes[1:])
    lines.append("Fixed-point results identical on every core: "
                 f"{'yes' if same else 'NO'} (the grid above, and every int16 slip code of four "
                 "sets through `sat_analytic_eval` and `sat_tire_eval` models 0..3: FNV-1a "
                 + ", ".join(f"{h:08x}" for h in hashes[0]) + ").")
    if host is not None:
        lines.append(f"The same hashes from a host build (cc, {platform.machine()}) of the same sources: "
                     f"{'yes' if host == hashes[0] else 'NO'}.")
    lines.append("")
    if not same or (host is not None and host != hashes[0]):
        die("the fixed-point results differ between cores or from the host")
    return {}


HOST_HASH_MAIN = """#include <stdint.h>
#include <stdio.h>
uint32_t bench_hash(int32_t set);
int main(void)
{
    for (int32_t k = 0; k < 4; k++) {
        printf("%08x\\n", (unsigned)bench_hash(k));
    }
    return 0;
}
"""


def host_hashes(out: pathlib.Path) -> list[int] | None:
    """bench_hash() of a host build (cc) of the same sources, or None without a cc."""
    import shutil

    cc = shutil.which("cc")
    if cc is None:
        return None
    d = out / "host"
    d.mkdir(parents=True, exist_ok=True)
    (d / "hash_main.c").write_text(HOST_HASH_MAIN)
    srcs = [s for group in sources().values() for s in group]
    run([cc, "-std=c99", "-O2", *[f"-I{ROOT / i}" for i in INCLUDES], "-o", str(d / "hash"),
         str(d / "hash_main.c"), *map(str, srcs)])
    return [int(x, 16) for x in run([str(d / "hash")]).split()]


def compiler() -> str:
    v = run([GCC, "--version"]).splitlines()[0]
    m = re.search(r"(\d+\.\d+\.\d+)", v)
    return f"arm-none-eabi-gcc {m.group(1) if m else v}"


def report_footprint(cores: list[str], builds: dict[str, Build], lines: list[str]) -> dict:
    out = {}
    lines.append("## Footprint")
    lines.append("")
    lines.append(f"{compiler()} `{' '.join(COMMON_FLAGS)}` (as above); text = code + constants "
                 "(.text + .rodata), bytes. Archives: every object of lib/ (all models, the "
                 "tables, the built-in sets) and of firmware/src/. Minimal images (linked with "
                 "`--gc-sections`, newlib-nano): a vector table, a reset handler and a main that "
                 "initialises the VI-3 set and evaluates it forever; bss is its own model state.")
    lines.append("")
    hdr = "| object |" + "".join(f" {c} text (of it const) / data / bss |" for c in cores)
    lines += [hdr, "|---|" + "---|" * len(cores)]
    per = {c: {} for c in cores}
    for c in cores:
        b = builds[c]
        for group in ("lib", "eps"):
            for obj in b.objs[group]:
                name, t, d, z = sizes_of([obj])[0]
                per[c][f"{group}/{name}"] = (t, rodata_of(obj), d, z)
    for key in per[cores[0]]:
        row = f"| {key.split('/', 1)[1]} |"
        for c in cores:
            t, r, d, z = per[c][key]
            row += f" {t} ({r}) / {d} / {z} |"
        lines.append(row)
    totals = {}
    for label, group in (("**libsat.a** (lib/)", "lib"), ("**libeps_core.a** (firmware/src)", "eps")):
        row = f"| {label} |"
        for c in cores:
            vals = [v for k, v in per[c].items() if k.startswith(group + "/")]
            t, r, d, z = (sum(v[i] for v in vals) for i in range(4))
            totals[(c, group)] = (t, d, z)
            row += f" **{t}** ({r}) / {d} / {z} |"
        lines.append(row)
    for variant, label in (("analytic", "minimal image, model 0 only"),
                           ("tire", "minimal image, `sat_tire_init` + `sat_tire_eval`")):
        row = f"| {label} |"
        for c in cores:
            _, t, d, z = sizes_of([builds[c].min_elf[variant]])[0]
            row += f" {t} / {d} / {z} |"
        lines.append(row)
    lines.append("")
    out["totals"] = totals
    out["per"] = per
    # the undefined symbols of libsat.a per target (tests/lib_checks/check_symbols.sh)
    check = ROOT / "tests/lib_checks/check_symbols.sh"
    lines.append("External symbols libsat.a needs (`tests/lib_checks/check_symbols.sh`, its "
                 "32-bit Arm rules: the listed AEABI helpers, the division helpers from init, "
                 "validation and estimator functions only; negative control: an evaluation that "
                 "divides, `tests/lib_checks/eval_divides.c`, must be refused):")
    lines.append("")
    lines.append("| core | check | needs | negative control |")
    lines.append("|---|---|---|---|")
    for c in cores:
        b = builds[c]
        r = subprocess.run([str(check), TOOL + "nm", str(b.archive("lib"))], capture_output=True,
                           text=True)
        bad = b.compile(ROOT / "tests/lib_checks/eval_divides.c", "checks")
        rn = subprocess.run([str(check), TOOL + "nm", str(bad)], capture_output=True, text=True)
        text = " ".join(r.stdout.split())
        needs = text.split(":", 1)[-1].strip() if r.returncode == 0 else text
        lines.append(f"| {c} | {'pass' if r.returncode == 0 else 'FAIL'} | {needs} | "
                     f"{'refused' if rn.returncode == 1 else 'NOT refused'} |")
        out.setdefault("symbols", {})[c] = (r.returncode == 0, rn.returncode == 1)
    lines.append("")
    # stack
    lines.append("Worst-case stack (bytes) from `-fstack-usage` and the call graph of "
                 "`-fcallgraph-info=su` (precompiled libgcc/newlib helpers: every push and "
                 "`sub sp` of their disassembly; for the others the larger of the two counts, "
                 "since gcc's leaves out the spill of by-value arguments; a call that is only "
                 "ever a tail call, a branch without link in the image, does not add its "
                 "caller's frame); the tick through "
                 "the fake port (its rx, tx and clock are the indirect calls):")
    lines.append("")
    lines.append("| root |" + "".join(f" {c} |" for c in cores) + " deepest path (" + cores[-1] + ") |")
    lines.append("|---|" + "---|" * len(cores) + "---|")
    stacks = {}
    roots = ["sat_analytic_eval", "sat_lut_model_eval", "sat_tire_eval", "eps_loop_tick",
             "sat_tire_init", "eps_loop_init_checked"]
    for c in cores:
        frames, edges = call_graph(builds[c])
        for r in roots:
            stacks[(c, r)] = worst_stack(frames, edges, r, {"fake_rx", "fake_tx", "fake_now_us"},
                                         builds[c].tail_only)
    for c in cores:
        frames, edges = call_graph(builds[c])
        stacks[(c, "activation")] = worst_stack(
            frames, edges, "eps_loop_tick", {"fake_rx", "fake_tx", "fake_now_us"},
            builds[c].tail_only, via="eps_params_switch")
        # background activation: its ticks never call sat_tire_init (eps_params_switch hands
        # the set over before; the speed section's ticks check it), so the paths into it go
        no_init = {f: {t for t in e if t != "sat_tire_init"} for f, e in edges.items()}
        stacks[(c, "tick_bg")] = worst_stack(frames, no_init, "eps_loop_tick",
                                             {"fake_rx", "fake_tx", "fake_now_us"},
                                             builds[c].tail_only)
        stacks[(c, "eps_loop_background")] = worst_stack(
            frames, edges, "eps_loop_background", set(), builds[c].tail_only)
    labels = {"activation": "`eps_loop_tick` through an activation (`eps_params_switch`)",
              "tick_bg": "`eps_loop_tick` with background activation (no path into "
                         "`sat_tire_init`)",
              "eps_loop_background": "`eps_loop_background` (the background loop's stack)"}
    for r in roots + list(labels):
        label = labels.get(r, f"`{r}`")
        row = f"| {label} |" + "".join(f" {stacks[(c, r)][0]} |" for c in cores)
        row += " " + " > ".join(stacks[(cores[-1], r)][1]) + " |"
        lines.append(row)
    lines.append("")
    out["stacks"] = stacks
    # structs
    lines.append("Caller-owned structs, `sizeof` in bytes:")
    lines.append("")
    lines.append("| struct |" + "".join(f" {c} |" for c in cores))
    lines.append("|---|" + "---|" * len(cores))
    ss = {c: struct_sizes(builds[c]) for c in cores}
    for s in STRUCTS:
        lines.append(f"| `{s}` |" + "".join(f" {ss[c][s]:,} |" for c in cores))
    lines.append("")
    out["structs"] = ss
    return out


def report_goals(cores: list[str], speed: dict | None, foot: dict | None, lines: list[str]) -> None:
    lines.append("## Goals")
    lines.append("")
    lines.append("| goal | measured | |")
    lines.append("|---|---|---|")
    g = GOALS
    if speed and CYCLE_CORE in speed:
        r = speed[CYCLE_CORE]["res"]
        a = mean(r["analytic"]["n"])
        f = mean(r["float"]["n"])
        fd = mean(r["float_mNm"]["n"])
        a_it, f_it = mean(r["analytic"]["n_it"]), mean(r["float"]["n_it"])
        lines.append(f"| M4F: `sat_analytic_eval` <= {g['analytic_m4_instr']} instructions, and "
                     f"fewer than the `float` formula alone | {a:.1f} ({a_it:.1f} with the "
                     f"instructions of failed IT conditions) vs {f:.1f} ({f_it:.1f}) | "
                     f"{met(max(a, a_it) <= g['analytic_m4_instr'] and a_it < f_it)} |")
        lines.append(f"| M4F: fewer instructions than the same formula in `float` with the FPU | "
                     f"{a:.1f} vs {fd:.1f} as a drop-in (int32 mdeg in, rounded mN·m out), vs "
                     f"{f:.1f} for the formula alone (float deg in, float N·m out) | "
                     f"{met(a < fd)} against the drop-in; {met(a < f)} against the formula alone |")
        own = {0: a, **{k: mean(r[f"lut{k}"]["n"]) for k in (1, 2, 3)}}
        over = {k: mean(r[f"tire{k}"]["n"]) - own[k] for k in range(4)}
        own_it = {0: a_it, **{k: mean(r[f"lut{k}"]["n_it"]) for k in (1, 2, 3)}}
        over_it = {k: mean(r[f"tire{k}"]["n_it"]) - own_it[k] for k in range(4)}
        worst = max(max(over.values()), max(over_it.values()))
        lines.append(f"| M4F: `sat_tire_eval` <= {g['tire_overhead']} instructions over the model's "
                     f"own eval (`sat_analytic_eval`, `sat_lut_model_eval`) | "
                     + ", ".join(f"model {k}: {v:+.1f} ({over_it[k]:+.1f})" for k, v in over.items())
                     + f" (with failed IT conditions in brackets) | {met(worst <= g['tire_overhead'])} |")
        lut = max(max(own[k] / a, own_it[k] / a_it) for k in (1, 2, 3))
        lines.append(f"| M4F: every table model <= {g['lut_ratio']:g} x the analytic eval "
                     f"(`sat_lut_model_eval` / `sat_analytic_eval`) | "
                     + ", ".join(f"model {k}: {own[k] / a:.3f} x ({own_it[k] / a_it:.3f} x)"
                                 for k in (1, 2, 3))
                     + f" | {met(lut <= g['lut_ratio'])} |")
        k = len(r["tick_cmd"]["n"])
        cyc = r["tick_cmd"]["mix"]["cycles"] / k
        lines.append(f"| M4: command tick <= {g['tick_m4_cycles']} cycles (estimate; tracking: "
                     f"one command, model 0) | {cyc:.0f} | {met(cyc <= g['tick_m4_cycles'])} |")
        w = speed[CYCLE_CORE]["worst"]
        ref = worst_of(w["cmd16"], True)["cycles"]
        top = worst_of(w["commit16"], True)["cycles"]
        lines.append(f"| M4: worst tick of 16 commits and the {AFTER_COMMITS} after <= "
                     f"{g['commit16_ratio']:g} x the 16-command tick (cycles, estimate) | "
                     f"{top:,} vs {ref:,}: {top / ref:.2f} x | "
                     f"{met(top <= g['commit16_ratio'] * ref)} |")
        gu = r["grip_update"]
        k = len(gu["n"])
        cyc = gu["mix"]["cycles"] / k
        lines.append(f"| M4: `sat_grip_update` <= {g['grip_m4_cycles']:,} cycles (estimate, mean "
                     f"over the samples) | {cyc:,.0f} (instructions {mean(gu['n']):,.0f}, "
                     f"{min(gu['n']):,}-{max(gu['n']):,}) | {met(cyc <= g['grip_m4_cycles'])} |")
        lines.append(f"| M4F: `sat_grip_update` stack <= {g['grip_stack']} B (measured) | "
                     f"{gu['stack']} B | {met(gu['stack'] <= g['grip_stack'])} |")
    if speed and "cortex-m0plus" in speed:
        r = speed["cortex-m0plus"]["res"]
        a = mean(r["analytic"]["n"])
        f = mean(r["float"]["n"])
        fd = mean(r["float_mNm"]["n"])
        lines.append(f"| M0+: `sat_analytic_eval` >= {g['m0_speedup']:g} x faster than the soft "
                     f"`float` formula alone | {f / a:.1f} x the formula alone ({a:.0f} vs {f:.0f} "
                     f"instructions), {fd / a:.1f} x the drop-in ({fd:.0f}; double "
                     f"{mean(r['double_mNm']['n']):.0f}) | {met(f / a >= g['m0_speedup'])} |")
    if foot and CYCLE_CORE in cores:
        for c, limit in g["lib_text"].items():
            if c in cores:
                t, d, z = foot["totals"][(c, "lib")]
                grip = sum(v[0] for k, v in foot["per"][c].items()
                           if k in ("lib/sat_grip.o", "lib/sat_scaled.o"))
                lines.append(f"| {CORES[c][2]}: libsat.a <= {limit:,} B text with every model and "
                             f"table, no .data/.bss | {t:,} B text, {d} data, {z} bss (without the "
                             f"grip estimator's sat_grip.o and sat_scaled.o: {t - grip:,} B) | "
                             f"{met(t <= limit and d == 0 and z == 0)} |")
        xcp = sum(v[0] for k, v in foot["per"][CYCLE_CORE].items() if k.startswith("eps/eps_xcp"))
        names = ", ".join(k.split("/", 1)[1] for k in foot["per"][CYCLE_CORE]
                          if k.startswith("eps/eps_xcp"))
        lines.append(f"| M4F: XCP slave <= {g['xcp_text_m4']:,} B text ({names}) | {xcp:,} B | "
                     f"{met(xcp <= g['xcp_text_m4'])} |")
        ev = max(foot["stacks"][(CYCLE_CORE, r)][0] for r in
                 ("sat_analytic_eval", "sat_lut_model_eval", "sat_tire_eval"))
        lines.append(f"| M4F: eval stack <= {g['eval_stack']} B (worst of the evals) | {ev} B | "
                     f"{met(ev <= g['eval_stack'])} |")
        tks = {c: foot["stacks"][(c, "eps_loop_tick")][0] for c in cores}
        tbg = {c: foot["stacks"][(c, "tick_bg")][0] for c in cores}
        lines.append(f"| worst-case tick stack <= {g['tick_stack']} B on every core (call graph) | "
                     "with background activation: "
                     + ", ".join(f"{c} {v} B" for c, v in tbg.items())
                     + "; activating in the tick (the default): "
                     + ", ".join(f"{c} {v} B" for c, v in tks.items())
                     + f" | {met(max(tbg.values()) <= g['tick_stack'])} with background "
                     f"activation; {met(max(tks.values()) <= g['tick_stack'])} in the tick |")
        if speed and all(c in speed for c in cores):
            plain = {c: libgcc_of(tick_runtime(speed[c])[0]) for c in cores}
            active = {c: libgcc_of(tick_runtime(speed[c])[1]) for c in cores}
            lines.append("| no libgcc helper in any tick on any core (executed in the emulator) | "
                         "ticks without an activation (commands tracking and ramping, idle, "
                         "SAT_STATUS, CLOCK_FAULT, the grip frames, every tick with background "
                         "activation): "
                         + ", ".join(f"{c} {runtime_text(v)}" for c, v in plain.items())
                         + "; ticks that activate (the default): "
                         + ", ".join(f"{c} {runtime_text(v)}" for c, v in active.items())
                         + f" | {met(not any(plain.values()))} without an activation; "
                         f"{met(not any(active.values()))} in a tick that activates |")
        lb = max(foot["structs"][c]["eps_loop_t"] for c in cores)
        lines.append(f"| `eps_loop_t` <= 4 KiB (every core measured) | {lb:,} B | "
                     f"{met(lb <= g['loop_bytes'])} |")
    lines.append("")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="tests/bench/target/run", description=__doc__.split("\n")[0])
    ap.add_argument("--cores", default=",".join(DEFAULT_CORES),
                    help=f"comma-separated, of {', '.join(CORES)} (default {','.join(DEFAULT_CORES)})")
    ap.add_argument("--build-dir", default=str(ROOT / "build/bench-target"))
    ap.add_argument("--only", choices=["speed", "footprint"])
    ap.add_argument("--out", help="also write the Markdown to this file")
    args = ap.parse_args(argv)
    cores = [c.strip() for c in args.cores.split(",") if c.strip()]
    for c in cores:
        if c not in CORES:
            die(f"unknown core {c} (known: {', '.join(CORES)})")
    try:
        import unicorn  # noqa: F401
    except ImportError:
        die("the Python package unicorn is missing (pip install 'sat-tools[test]')")
    builds = {}
    for c in cores:
        b = Build(c, pathlib.Path(args.build_dir))
        b.build()
        builds[c] = b
    lines = ["# Speed and footprint on Cortex-M (tests/bench/target/run)", ""]
    speed = foot = None
    if args.only != "footprint":
        speed = {c: measure_speed(builds[c]) for c in cores}
        report_speed(cores, speed, lines, host_hashes(pathlib.Path(args.build_dir)))
        report_worst(cores, speed, lines)
    if args.only != "speed":
        foot = report_footprint(cores, builds, lines)
    report_goals(cores, speed, foot, lines)
    text = "\n".join(lines)
    print(text)
    if args.out:
        pathlib.Path(args.out).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
