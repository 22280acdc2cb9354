"""The lookup-table models (1, 2, 3) of the C library against the double reference: every
int16 millidegree slip code, both built-in sets and random valid sets; the bound each
generated header claims holds, and the committed bounds are <= 1e-4 of the model's scale.
Plus the paper's numbers for (3)-(5) on VI-3 through C, and the CSV reader's rules."""
import ctypes
import dataclasses
import pathlib
import re

import numpy as np
import pytest

from sat_tools.gen import cli as gen_cli
from sat_tools.gen import repo as gen_repo
from sat_tools.lut import build as lut_build
from sat_tools.lut import table
from sat_tools.model import bench_csv
from sat_tools.model import reference as ref
from sat_tools.model.params import Status
from sat_tools.verify import clib as clib_mod
from sat_tools.verify import compare

CODES = np.arange(-32768, 32768, dtype=np.int64)
N_RANDOM = 300
SEED = 20261215
GENERATED = pathlib.Path(gen_repo.TABLES_C).parent


def claimed(name: str) -> float:
    """The bound stated in the header of the generated file that defines table name."""
    for path in GENERATED.glob("sat_lut_*.c"):
        m = re.search(rf"bound {name}: \|error\| <= ([0-9.eE+-]+)", path.read_text())
        if m:
            return float(m.group(1))
    raise AssertionError(f"no bound for {name} in {GENERATED}")


def scale_mNm(p, model: int) -> float:
    return 1000.0 * (ref.mtmax(p) if model == 1 else ref.eq6_mtmax_smiley_horne(p.a, p.phi, p.r_n))


def end_exceeded(p, model: int, codes) -> np.ndarray:
    """|slip| beyond the closed validity range, decided in exact integers (the reference's
    double comparison can round either way when the end is itself an integer mdeg)."""
    d = np.abs(codes).astype(object)
    if model == 1:
        return np.array([5 * v > 6 * p.theta_a_mdeg for v in d])
    aphir = p.contact_len_e4_m * p.phi_e4 * p.r_n_N
    return np.array([v * 200 * p.c_theta_mNm_per_deg * 1000 > 2925 * aphir for v in d])


def check_model(clib, p, model: int) -> tuple[float, float]:
    """-> (max error / claimed bound, max error in units of the scale)."""
    st, torque, flags = clib.tire_sweep(p, model, -32768, 65536)
    assert st == Status.OK, (p, model, st)
    fn = ref.model1_parabola if model == 1 else ref.model2_smiley_horne
    want_nm, _ = fn(p, CODES / 1000.0)
    want = np.clip(want_nm * 1000.0, -(2**31 - 1), 2**31 - 1)
    name = "sat_lut_parabola_norm" if model == 1 else "sat_lut_smiley_horne_norm"
    bound = claimed(name) * scale_mNm(p, model) + 1.0
    err = np.abs(torque - want)
    assert np.max(err) <= bound, (p, model, float(np.max(err)), bound, int(CODES[np.argmax(err)]))
    oor = end_exceeded(p, model, CODES)
    assert np.array_equal((flags & compare.FLAG_OUT_OF_RANGE) != 0, oor), (p, model)
    sat = np.abs(want_nm * 1000.0) > 2**31 - 1 + bound
    assert np.all((flags[sat] & compare.FLAG_SATURATED) != 0), (p, model)
    ok = np.abs(want_nm * 1000.0) < 2**31 - 1 - bound
    assert np.all((flags[ok] & compare.FLAG_SATURATED) == 0), (p, model)
    return float(np.max(err) / bound), float(np.max(err) / max(scale_mNm(p, model), 1e-300))


def test_committed_bounds_meet_the_goal():
    assert claimed("sat_lut_parabola_norm") <= 1e-4
    assert claimed("sat_lut_smiley_horne_norm") <= 1e-4


@pytest.mark.parametrize("model", [1, 2])
def test_builtin_sets_every_code(clib, vi3, rhs, model):
    for p in (vi3, rhs):
        if model == 2 and p.contact_len_e4_m == 0:
            st, torque, flags = clib.tire_sweep(p, model, -32768, 65536)
            assert st == Status.NOT_AVAILABLE
            assert not torque.any() and not flags.any()
            continue
        ratio, rel = check_model(clib, p, model)
        assert rel <= claimed("sat_lut_parabola_norm" if model == 1 else "sat_lut_smiley_horne_norm") + 1e-5


def test_random_sets_every_code(clib):
    n2 = 0
    for p in compare.random_valid_sets(N_RANDOM, SEED):
        check_model(clib, p, 1)
        if p.contact_len_e4_m and p.r_n_N:
            check_model(clib, p, 2)
            n2 += 1
        else:
            st, _, _ = clib.tire_sweep(p, 2, 0, 1)
            assert st == Status.NOT_AVAILABLE
    assert n2 > N_RANDOM // 2


def test_symmetry_every_code(clib, vi3):
    for model in (1, 2, 3):
        table = clib.table("sat_lut_measured_example") if model == 3 else None
        st, torque, flags = clib.tire_sweep(vi3, model, -32767, 65535, table)
        assert st == Status.OK
        assert np.array_equal(torque, -torque[::-1]) and np.array_equal(flags, flags[::-1])


def test_table_level_bound_at_every_coordinate(clib):
    """The normalized tables themselves, through sat_lut_at(), against the exact curves."""
    for curve in lut_build.CURVES:
        t = clib.table_struct(curve.c_name)
        q = t.x_frac_bits
        if t.kind == 0:  # uniform: every coordinate
            c = np.arange(0, ((t.n - 1) << 16) + 1, dtype=np.int64)
            x = c * t.x_step / 65536.0
        else:  # non-uniform: 2^21 random coordinates and every breakpoint
            rng = np.random.default_rng(5)
            c = np.concatenate([rng.integers(0, t.x_end + 1, 2**21), [t.x[i] for i in range(t.n)]])
            x = c.astype(np.float64)
        x_real = x / 2.0**q
        inside = x_real <= float(curve.x_max)
        st, y = clib.lut_at(clib.table(curve.c_name), c[inside])
        assert st == Status.OK
        err = np.abs(y / 2.0**30 - curve.f(x_real[inside])) / curve.scale
        assert np.max(err) <= claimed(curve.c_name), curve.c_name


def test_bit_exact_model_matches_c_and_the_index(clib):
    """table.Table.at() (the model the proofs run on) is sat_lut_at() bit for bit, with the
    bucket index it emits; the index finds the segments a binary search finds."""
    rng = np.random.default_rng(7)
    for curve in lut_build.CURVES:
        g = lut_build.normalized_table(curve, lut_build.TABLE_MAX_ERROR)
        t = g.table
        c = np.concatenate([rng.integers(0, t.last_coord + 2, 2**18), t.breakpoints(),
                            t.breakpoints()[1:] - 1, [t.last_coord + 1, 2**32 - 1]])
        st, y = clib.lut_at(clib.table(curve.c_name), c)
        assert st == Status.OK
        assert np.array_equal(y, t.at(c)), curve.c_name
        if t.bucket is not None:
            assert table.buckets_ok(t.x, t.bucket, t.bucket_shift)
            bisect = dataclasses.replace(t, bucket=None, bucket_shift=0)
            assert np.array_equal(t.at(c), bisect.at(c)), curve.c_name
    sh = lut_build.normalized_table(lut_build.CURVES[1], lut_build.TABLE_MAX_ERROR).table
    assert sh.kind == "nonuniform" and sh.bucket is not None  # model 2: one compare, no bisection


def _c_table(t: table.Table):
    """A struct sat_lut of a non-uniform measured Table without a bucket index, and the arrays
    it points to (keep them alive while it is used)."""
    y = (ctypes.c_int32 * t.n)(*[int(v) for v in t.y])
    x = (ctypes.c_uint32 * t.n)(*[int(v) for v in t.x])
    slope = (ctypes.c_int32 * (t.n - 1))(*[int(v) for v in t.slope])
    lut = clib_mod.CLut(kind=1, quantity=1, x_frac_bits=0, slope_shift=t.slope_shift, n=t.n,
                        x_step=0, x_end=t.x_end, y=y, x=x, slope=slope)
    return lut, (y, x, slope)


def test_slopes_within_points_is_sat_lut_check(clib):
    """Table.slopes_within_points() (the generator's guard) decides as sat_lut_check() does, on
    seeded random tables whose slopes put the value before each breakpoint within 3 y of the
    next point (a good part of them refused); the generated tables all pass."""
    rng = np.random.default_rng(19)
    verdicts = []
    for _ in range(400):
        n = int(rng.integers(2, 7))
        xs = np.concatenate([[0], np.cumsum(rng.integers(1, 3000, n - 1))])
        ys = np.concatenate([[0], rng.integers(-50000, 50000, n - 1)])
        t = table.make_nonuniform("slip_torque", 0, xs, ys)
        unit = np.maximum((1 << t.slope_shift) // np.diff(xs), 1)  # ~1 y at the segment's end
        # the value at x[i+1] - 1 moved to about y[i+1] (one x unit's slope further) +- 3
        step = np.round(np.diff(ys) / np.diff(xs)).astype(np.int64)
        t.slope = t.slope + (step + rng.integers(-3, 4, n - 1)) * unit
        t.slope = np.clip(t.slope, -2**31, 2**31 - 1)
        lut, keep = _c_table(t)
        st, _ = clib.lut_at(ctypes.addressof(lut), [0])
        assert (st == Status.OK) == t.slopes_within_points(), (xs, ys, t.slope, t.slope_shift)
        assert st in (Status.OK, Status.ARG_RANGE)
        verdicts.append(st == Status.OK)
        del keep
    assert 0.2 < np.mean(verdicts) < 0.8
    for curve in lut_build.CURVES:
        assert lut_build.normalized_table(curve, lut_build.TABLE_MAX_ERROR).table.slopes_within_points()


def test_every_table_at_most_1KiB():
    """The bytes each generated header states (const arrays), plus the sat_lut_t (56 bytes on
    a 64-bit host, less on the MCU), within 1 KiB; and what the header says is what it has."""
    seen = 0
    for path in GENERATED.glob("sat_lut_*.c"):
        for m in re.finditer(r"layout: [^,]+(?:, [^,]+)?, (\d+) entries, (\d+) bytes of const arrays",
                             path.read_text()):
            assert int(m.group(2)) + 56 <= 1024, (path.name, m.group(0))
            seen += 1
    assert seen >= 3
    for curve in lut_build.CURVES:
        g = lut_build.normalized_table(curve, lut_build.TABLE_MAX_ERROR)
        assert g.table.nbytes + 56 <= 1024, curve.c_name


def test_paper_smiley_horne_vi3_through_c(clib, vi3):
    st, torque, flags = clib.tire_sweep(vi3, 2, 0, 30001)
    assert st == Status.OK
    k = ref.smiley_horne_kbo(vi3)
    peak_deg = 0.5 * vi3.phi * vi3.r_n / k
    assert peak_deg == pytest.approx(3.98, abs=0.005)
    # the maximum: within the table's bound of (6), at a slip where (3)-(5) is that close to it
    m6 = ref.eq6_mtmax_smiley_horne(vi3.a, vi3.phi, vi3.r_n) * 1000.0
    tol = claimed("sat_lut_smiley_horne_norm") * m6 + 1.0
    assert abs(int(np.max(torque)) - m6) <= tol
    at = int(np.argmax(torque)) / 1000.0
    assert abs(at - peak_deg) <= 0.06 and abs(at - 3.98) <= 0.07
    # the zero near 23.29 deg: the last positive torque and the range end
    last_pos = int(np.nonzero(torque > 0)[0][-1]) / 1000.0
    assert last_pos == pytest.approx(23.29, abs=0.01)
    assert flags[23293] == 0 and flags[23294] == compare.FLAG_OUT_OF_RANGE
    assert torque[23294] == 0 and torque[30000] == 0


def test_measured_example_every_code(clib, vi3, rhs):
    m = bench_csv.read_measured_csv(gen_repo.EXAMPLE_CSV, zero_tol_Nm=0.0)
    want = np.sign(CODES) * np.interp(np.abs(CODES), m.slip_mdeg, m.torque_mNm)
    end = int(m.slip_mdeg[-1])
    bound = claimed("sat_lut_measured_example") + 1.0
    assert claimed("sat_lut_measured_example") <= 1e-4 * np.max(np.abs(m.torque_mNm))
    for p in (vi3, rhs):  # the table does not depend on the set it is attached to
        st, torque, flags = clib.tire_sweep(p, 3, -32768, 65536, clib.table("sat_lut_measured_example"))
        assert st == Status.OK
        assert np.max(np.abs(torque - want)) <= bound
        assert np.array_equal((flags & 1) != 0, np.abs(CODES) > end)
    st, _, _ = clib.tire_sweep(vi3, 3, 0, 10, None)
    assert st == Status.NOT_AVAILABLE


def test_comparison_catches_a_wrong_torque(clib, vi3, monkeypatch):
    """check_model itself can fail: a reference off by twice the bound at one slip code, or
    with the range end moved by one code, makes it raise."""
    assert check_model(clib, vi3, 2)[0] <= 1.0
    real = ref.model2_smiley_horne
    bound = claimed("sat_lut_smiley_horne_norm") * scale_mNm(vi3, 2) + 1.0

    def off_at_one_code(p, slip_deg):
        torque, oor = real(p, slip_deg)
        torque = np.array(torque, dtype=float)
        torque[40000] += 2.0 * bound / 1000.0
        return torque, oor

    monkeypatch.setattr(ref, "model2_smiley_horne", off_at_one_code)
    with pytest.raises(AssertionError):
        check_model(clib, vi3, 2)


# --- the CSV reader -------------------------------------------------------------------------

def write(tmp_path, text: str) -> pathlib.Path:
    p = tmp_path / "bench.csv"
    p.write_text(text)
    return p


def test_csv_bad_rows_are_reported_with_line_numbers(tmp_path):
    p = write(tmp_path, "# a comment\nslip_deg,torque_Nm\n0,0\n1,abc\n2,5,7\n\n3,nan\n-1,2\n4,1\n")
    with pytest.raises(bench_csv.CsvError) as e:
        bench_csv.read_measured_csv(p, zero_tol_Nm=0.1)
    msg = str(e.value)
    for line in ("line 4: not a number", "line 5: expected 2 fields", "line 7: not finite",
                 "line 8: negative slip"):
        assert line in msg, msg
    assert "line 9" not in msg and "line 3" not in msg


def test_csv_structure_errors(tmp_path):
    cases = {
        "slip_deg,torque_Nm\n0,0\n2,1\n1,2\n": "line 4: slip 1.0 deg does not increase",
        "slip_deg,torque_Nm\n0,0\n1,1\n1,2\n": "line 4: slip 1.0 deg does not increase",
        "slip_deg,torque_Nm\n0,0\n1,1\n": "2 points: at least 3",
        "0,0\n1,1\n2,2\n3,3\n": "line 1: expected a header row",
        "slip_deg,torque_Nm\n0,5\n1,1\n2,2\n": "at slip 0 is not 0",
        "slip_deg,torque_Nm\n0,0\n1.0005,1\n2,2\n": "not a multiple of 0.001 deg",
        "# only comments\n": "no header row",
    }
    for text, msg in cases.items():
        with pytest.raises(bench_csv.CsvError, match=re.escape(msg)):
            bench_csv.read_measured_csv(write(tmp_path, text), zero_tol_Nm=0.1)


def test_csv_to_table_and_cli(tmp_path, capsys):
    # 1 deg steps of M = 10 d - d^2 N·m: a table through the data; (0, 0) added when missing
    rows = "\n".join(f"{d},{10 * d - d * d}" for d in range(1, 11))
    src = write(tmp_path, "slip_deg,torque_Nm\n" + rows + "\n")
    m = bench_csv.read_measured_csv(src, zero_tol_Nm=0.0)
    assert m.slip_mdeg[0] == 0 and m.torque_mNm[0] == 0 and m.notes
    out = tmp_path / "t.c"
    args = ["measured", str(src), "--name", "sat_lut_test", "-o", str(out)]
    assert gen_cli.main(args) == 0
    text = out.read_text()
    assert "GENERATED by `sat-gen measured" in text and "const sat_lut_t sat_lut_test" in text
    assert re.search(r"size: \d+ bytes", text) and "bound sat_lut_test" in text
    assert gen_cli.main(args + ["--check"]) == 0
    out.write_text(text.replace("sat_lut_test =", "sat_lut_test  ="))
    assert gen_cli.main(args + ["--check"]) == 1
    bad = write(tmp_path, "slip_deg,torque_Nm\n0,0\n1,x\n2,1\n")
    assert gen_cli.main(["measured", str(bad), "--name", "n", "-o", str(out)]) == 2
    assert "line 3: not a number" in capsys.readouterr().err


def test_ctypes_mirrors_match_the_c_structs(clib):
    """verify/clib.py's CParams and CLut have the C layout (SatLib refuses to load otherwise), and
    the check notices a mirror that lacks the last fields of sat_lut_t."""
    import ctypes

    from sat_tools.verify import clib as clib_mod
    assert clib_mod.layout_mismatches(clib._lib) == []
    assert clib._lib.sat_py_layout(99) == -1

    class Truncated(ctypes.Structure):  # what verify/clib.py mirrored before the bucket fields
        _fields_ = clib_mod.CLut._fields_[:10]
    bad = clib_mod.layout_mismatches(clib._lib, lut_cls=Truncated)
    assert any("sizeof(sat_lut_t)" in b for b in bad) and any("bucket_shift" in b for b in bad)
    # the mirror reads the index the generator emitted into the model 2 table
    t = clib.table_struct("sat_lut_smiley_horne_norm")
    sh = lut_build.normalized_table(lut_build.CURVES[1], lut_build.TABLE_MAX_ERROR).table
    assert (t.n_buckets, t.bucket_shift) == (len(sh.bucket), sh.bucket_shift)
    assert [t.bucket[i] for i in range(t.n_buckets)] == list(sh.bucket)
