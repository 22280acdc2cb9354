"""tests/bench/target/bench_xcp_target.py [--cores LIST] [--out DIR]: the loop ticks of the XCP slave
(tests/bench/bench_xcp_cases.h) on emulated Cortex-M cores, with the emulator, compiler flags
and Cortex-M4 cycle model of bench_target.py (whose Build and Emu it uses, with
bench_xcp_target.c as the harness). Per case: instructions of eps_loop_tick (mean, min-max
over 50 ticks), the M4 cycle estimate, and the share of the XCP slave (the case minus the tick
of the loop without it). docs/xcp.md, "Time per tick", has the table."""
from __future__ import annotations

import argparse
import pathlib
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import bench_target as bt  # noqa: E402

CASES = ["idle_no_xcp", "idle", "short_upload", "upload_meas", "download", "commit", "checksum",
         "daq", "worst", "checksum_table", "load_table"]
TICKS = 50


def sources() -> dict[str, list[pathlib.Path]]:
    out = dict(ORIG_SOURCES())
    out["harness"] = [HERE / "bench_xcp_target.c"]
    return out


ORIG_SOURCES = bt.sources


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cores", default="cortex-m0plus,cortex-m4f,cortex-m7")
    ap.add_argument("--out", type=pathlib.Path, default=None, help="build directory")
    args = ap.parse_args(argv)
    bt.sources = sources
    out = args.out or pathlib.Path(tempfile.mkdtemp(prefix="xcp-bench-"))
    cores = args.cores.split(",")
    rows: dict[str, dict[str, tuple[float, int, int, float | None]]] = {}
    for core in cores:
        build = bt.Build(core, out)
        build.build()
        emu = bt.Emu(build)
        for k, case in enumerate(CASES):
            if emu.call("bench_xcp_setup", k, target="bench_xcp_setup")["r0"] != 0:
                bt.die(f"{core}: bench_xcp_setup({case}) failed")
            errors = emu.read_u32("bench_xcp_errors")
            n, cycles = [], 0
            for _ in range(TICKS):
                r = emu.call("bench_xcp_tick", k, target="eps_loop_tick")
                n.append(len(r["trace"]))
                if core == bt.CYCLE_CORE:
                    cycles += emu.mix(r["trace"], -1)["cycles"]
            if emu.read_u32("bench_xcp_errors") != errors:
                bt.die(f"{core}: {case}: negative responses")
            rows.setdefault(case, {})[core] = (
                sum(n) / len(n), min(n), max(n),
                cycles / TICKS if core == bt.CYCLE_CORE else None)
    base = rows["idle_no_xcp"]
    print("## XCP: one loop tick (10 ms period, every tick an event of channel 0) per case")
    print()
    hdr, sep = "| case |", "|---|"
    for c in cores:
        hdr += f" {c}: instructions (min-max) | of it XCP |"
        sep += "---|---|"
        if c == bt.CYCLE_CORE:
            hdr += " M4 cycles (estimate) | of it XCP |"
            sep += "---|---|"
    print(hdr)
    print(sep)
    for case in CASES:
        row = f"| {case} |"
        for c in cores:
            mean, lo, hi, cyc = rows[case][c]
            row += f" {mean:,.1f} ({lo}-{hi}) | {mean - base[c][0]:,.1f} |"
            if c == bt.CYCLE_CORE:
                row += f" {cyc:,.1f} | {cyc - base[c][3]:,.1f} |"
        print(row)
    print()
    print(bt.CYCLE_MODEL)
    return 0


if __name__ == "__main__":
    sys.exit(main())
