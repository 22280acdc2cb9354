#!/usr/bin/env python3
"""Writes the seed inputs of fuzz_rx into tests/fuzz/corpus/ (format: see fuzz_rx.c).

Each seed exercises one rule of the protocol so that the fuzzer starts from the deep paths:
commands on every model/set, parameter staging/commit/read, every E2E outcome, overload,
timeout and recovery. Run it again after changing the record format:
    python3 tests/fuzz/make_corpus.py
"""
import pathlib
import struct

OUT = pathlib.Path(__file__).resolve().parent / "corpus"
FIX_CRC, TICK = 0x08, 0x10
STEP = {0: 0, 1: 1, 499: 2, 1000: 3, 2500: 5, 21000: 6, 150000: 7}


def rec(sel, payload7, *, dlc=8, flags=0, crc=True, tick=True, step=1000, id_lo=0, crc_byte=0):
    ctrl = flags | (FIX_CRC if crc else 0) | (TICK if tick else 0) | (STEP[step] << 5)
    return bytes([ctrl, sel, id_lo, dlc, crc_byte]) + bytes(payload7)


def cmd(counter, model=0, fl=5000, fr=-2500, pset=0, seq=0, **kw):
    return rec(0, bytes([(counter & 15) | (model << 4)]) + struct.pack("<hhBB", fl, fr, pset, seq), **kw)


def pw(counter, pset, pid, op, value, **kw):
    return rec(1, bytes([(counter & 15) | (pset << 4), pid, op]) + struct.pack("<i", value), **kw)


VI3 = [267000, 5000, 13000, 11000, 2250, 7000, 27000]


def seeds():
    yield "cmds_all_models_sets", b"\x0f" + b"".join(
        cmd(i % 15, model=i % 5, pset=(i // 5) % 18, fl=(i * 997) % 32000 - 16000, seq=i)
        for i in range(60))
    yield "param_commit_use", b"\x0f" + b"".join(
        [pw(i, 5, i + 1, 0, v, tick=False) for i, v in enumerate(VI3)]
        + [pw(7, 5, 0, 2, 0), pw(8, 5, 1, 1, 0), cmd(0, pset=5), pw(9, 5, 9, 0, 1),
           pw(10, 5, 4, 0, 4999), pw(11, 5, 1, 7, 3), pw(12, 5, 3, 0, 4000), pw(13, 5, 0, 2, 0),
           pw(14, 5, 0, 3, 0), pw(0, 3, 1, 1, 0), cmd(1, pset=3), cmd(2, model=3, pset=0)])
    yield "e2e_outcomes", b"\x0f" + b"".join([
        cmd(9, tick=False), cmd(9, tick=False), cmd(10, tick=False), cmd(12, tick=False),
        cmd(0, tick=False), cmd(4, tick=False), cmd(5, tick=False), cmd(15, tick=False),
        cmd(6, crc=False, crc_byte=0x55, tick=False), cmd(6, dlc=7, tick=False),
        cmd(6, dlc=15, tick=False), cmd(6, flags=0x02, tick=False), cmd(6, flags=0x04, tick=False),
        cmd(6, flags=0x01, tick=False), rec(2 | (1 << 2), bytes(7), id_lo=0x11, tick=False),
        rec(3, bytes(7), id_lo=0x22, tick=False), pw(0, 0, 1, 1, 0, tick=False),
        pw(0, 0, 1, 1, 0, tick=False), pw(5, 0, 1, 1, 0), cmd(6)])
    yield "overload", b"\x00" + b"".join(
        [cmd(i % 15, seq=i, tick=False) for i in range(40)]
        + [pw(i % 15, 0, 1, 1, 0, tick=False) for i in range(40)] + [cmd(40 % 15)])
    yield "timeout_recovery", b"\x0f" + b"".join(
        [cmd(0), rec(2, bytes(7), id_lo=0x00, step=21000), rec(2, bytes(7), step=150000),
         cmd(1), cmd(2, step=2500), cmd(3, step=499), cmd(4, step=0), cmd(5, step=1)])


def main():
    OUT.mkdir(exist_ok=True)
    for name, data in seeds():
        (OUT / name).write_bytes(data)
        print(f"{OUT / name}: {len(data)} bytes")


if __name__ == "__main__":
    main()
