#!/usr/bin/env python3
"""Writes the seed inputs of fuzz_rx into tests/fuzz/corpus/ (format: see fuzz_rx.c).

Each seed exercises one rule of the protocol or one fault so that the fuzzer starts from the
deep paths: commands on every model/set, parameter staging/commit/read, every E2E outcome,
overload, timeout and recovery; and, through the action records, tracking then a commit on
set 0 and on a free set racing commands, rx event bursts beyond the drain bound, tx refusals,
clock jumps (backward, far ahead, the 2^32 wrap) and slow ticks, on the four configuration
profiles. Run it again after changing the record format:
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

ACTION = 0x1E  # id select 2 with bits 2..4 = 7: an action record
A_CMD, A_SET, A_PW, A_EVENTS, A_RXERR, A_TXREF, A_JUMP, A_EXEC = range(8)


def cfg(max_per_tick=16, ramp=0, profile=0):
    """byte 0: max_per_tick, ramp index (1000, 100000, 1, 1e7 N·m/s), profile (see fuzz_rx.c)"""
    return bytes([(max_per_tick - 1) | (ramp << 4) | (profile << 6)])


def act(kind, args, *, tick=False, step=1000):
    ctrl = (TICK if tick else 0) | (STEP[step] << 5)
    args = bytes(args) + bytes(8 - len(args))
    return bytes([ctrl, ACTION, kind, 8]) + args


def vcmd(model=0, fl=5000, fr=-5000, pset=0, seq=0, **kw):
    return act(A_CMD, bytes([model]) + struct.pack("<hhBB", fl, fr, pset, seq), **kw)


def vset(slot, b5=0x7F, b6=0x40, b7=0x30, b8=0x40, b9=0x21, b10=0x80, b11=0x21, **kw):
    return act(A_SET, bytes([slot, b5, b6, b7, b8, b9, b10, b11]), **kw)


def vpw(slot, pid, op, value, **kw):
    return act(A_PW, bytes([slot, pid, op]) + struct.pack("<i", value), **kw)


def events(*kinds, n=None, **kw):
    kinds = list(kinds) + [kinds[-1]] * (7 - len(kinds))
    return act(A_EVENTS, bytes([(n if n is not None else len(kinds)) - 1]) + bytes(kinds), **kw)


def jump(delta_us):
    return act(A_JUMP, struct.pack("<i", delta_us))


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


    # tracking at M_tmax (ramp 100000), then set 0 and a free set committed racing commands
    yield "track_commit_race", cfg(ramp=1) + b"".join(
        [vcmd(seq=i, tick=True) for i in range(8)]
        + [vcmd(seq=8), vset(0), vcmd(seq=9, tick=True), vcmd(seq=10, tick=True)]
        + [vset(5), vcmd(pset=5, seq=11, tick=True)]
        + [vcmd(pset=5, seq=12 + i, tick=True) for i in range(8)]
        + [vset(0, b5=0xFF), vcmd(seq=30, tick=True), vcmd(seq=31, tick=True)])
    yield "param_ops", cfg() + b"".join(
        [vpw(3, pid, 0, v) for pid, v in zip(range(1, 8), VI3, strict=False)]
        + [vpw(3, 1, 1, 0), vpw(3, 0, 2, 0, tick=True), vpw(3, 1, 1, 0), vpw(3, 2, 0, 4000),
           vpw(3, 0, 3, 0), vpw(3, 8, 0, 1), vpw(3, 1, 9, 5), vpw(3, 0, 2, 0, tick=True),
           vcmd(pset=3, model=2, tick=True), vcmd(pset=1, model=2, seq=1, tick=True)])
    # degraded answers of every kind while ramping, then valid again
    yield "degraded_mix", cfg(ramp=1) + b"".join(
        [vcmd(seq=i, tick=True) for i in range(6)]
        + [vcmd(model=4 + i % 12, seq=i, tick=True) for i in range(4)]
        + [vcmd(model=2, pset=1, tick=True), vcmd(pset=9, tick=True), vcmd(model=3, tick=True),
           vcmd(pset=200, tick=True), vcmd(seq=50, tick=True), vcmd(seq=51, tick=True)])
    # bursts beyond max_rx_per_tick 4: events and read errors ahead of the commands
    yield "rx_event_bursts", cfg(ramp=1, profile=1) + b"".join(
        [vcmd(seq=i, tick=True) for i in range(6)]
        + [events(3, 4, 2, 0x99, 3, n=30), act(A_RXERR, [9]), vcmd(seq=7), vcmd(seq=8, tick=True)]
        + [vcmd(seq=9 + i, tick=True) for i in range(12)]
        + [events(5, n=1), rec(2, bytes(7), step=21000), rec(2, bytes(7), step=1000),
           events(6, n=1), vcmd(seq=40, tick=True), vcmd(seq=41, tick=True)])
    yield "tx_refusals", cfg(ramp=1) + b"".join(
        [vcmd(seq=i, tick=True) for i in range(6)]
        + [act(A_TXREF, [3, 1, 0])] + [vcmd(seq=10 + i) for i in range(6)] + [vcmd(seq=16, tick=True)]
        + [act(A_TXREF, [0, 0, 2])] + [vcmd(seq=20 + i, tick=True) for i in range(5)]
        + [act(A_TXREF, [0, 0, 3])] + [vcmd(pset=9, seq=30 + i, tick=True) for i in range(5)]
        + [act(A_TXREF, [0, 0, 1]), vcmd(seq=40, tick=True), vcmd(seq=41, tick=True)])
    # the clock: backward, far ahead (10 s), slow ticks, back and forth across the wrap
    yield "clock_faults", cfg(ramp=1) + b"".join(
        [vcmd(seq=i, tick=True) for i in range(6)]
        + [vcmd(seq=6), jump(-5000), vcmd(seq=7), jump(1000), jump(-1), vcmd(seq=8), jump(30000),
           jump(10000000), vcmd(seq=9), jump(25000), act(A_EXEC, [0xE9, 0x03], tick=True),
           act(A_EXEC, [0, 0]), vcmd(seq=10), jump(-0x7FFFFFFF), vcmd(seq=11), jump(0x7FFFFFFF),
           vcmd(seq=12, tick=True)])
    yield "fast_period_slow_ramp", cfg(ramp=2, profile=2) + b"".join(
        [vcmd(seq=i, tick=True, step=(0, 1, 499, 1000)[i % 4]) for i in range(40)]
        + [vcmd(pset=9, tick=True), vcmd(seq=60, tick=True, step=21000)])
    # 2^31 - 1000 us jumps at 50 us: overruns saturates at UINT32_MAX after about 100
    yield "overruns_saturate", cfg(ramp=1, profile=2) + b"".join(
        [vcmd(seq=i, tick=True, step=0) for i in range(3)]
        + [rec for i in range(104) for rec in (vcmd(seq=i), jump(0x7FFFFFFF - 999))]
        + [vcmd(seq=1, tick=True)])
    yield "slow_period_fast_ramp", cfg(max_per_tick=2, ramp=3, profile=3) + b"".join(
        [vcmd(seq=i, fl=-3000 + 700 * i, tick=(i % 3 == 2), step=150000) for i in range(24)]
        + [vset(0, b6=0x10), vcmd(seq=99, tick=True, step=150000), jump(300000)])


def main():
    OUT.mkdir(exist_ok=True)
    for name, data in seeds():
        (OUT / name).write_bytes(data)
        print(f"{OUT / name}: {len(data)} bytes")


if __name__ == "__main__":
    main()
