"""Self-test of the mutation driver (tests/mutation/mutate.py): the mutants of a tiny fixture
file, what is never mutated, the equivalents list and its stale entries, the presets of the
builds and the order of the stages that judge a mutant. Run by ./tests/run's
mutation step before the seeded sample."""
from __future__ import annotations

import dataclasses
import pathlib
import sys

import pytest

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import mutate  # noqa: E402

FIXTURE = (HERE / "fixture" / "tiny.c").read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def mutants():
    return {m.id: m for m in mutate.mutants_of("tiny.c", FIXTURE)}


def line_of(text: str) -> int:
    return next(n for n, line in enumerate(FIXTURE.splitlines(), 1) if text in line)


@pytest.mark.parametrize("snippet,col_of,op,new", [
    ("int32_t x = a + 0x1Fu;", "+", "arith_add_sub", "-"),
    ("int32_t x = a + 0x1Fu;", "0x1Fu", "const_inc", "0x20u"),
    ("int32_t x = a + 0x1Fu;", "0x1Fu", "const_dec", "0x1Eu"),
    ("if ((a < b)", "<", "rel_lt_le", "<="),
    ("if ((a < b)", "<", "rel_lt_ge", ">="),
    ("if ((a < b)", "&&", "bool_and_or", "||"),
    ("if ((a < b)", "!", "bool_not_del", ""),
    ("if ((a < b)", "==", "rel_eq_ne", "!="),
    ("if ((a < b)", "if", "if_true", "1"),
    ("if ((a < b)", "if", "if_false", "0"),
    ("x += *p;", "x", "stmt_del", ""),
    ("x += *p;", "+=", "arith_add_assign_sub_assign", "-="),
    ("x = x << 1;", "<<", "arith_shl_shr", ">>"),
    ("return x;", "return", "stmt_del", ""),
])
def test_known_mutants_are_generated(mutants, snippet, col_of, op, new):
    line = line_of(snippet)
    col = FIXTURE.splitlines()[line - 1].index(col_of) + 1
    m = mutants.get(f"tiny.c:{line}:{col}:{op}")
    assert m is not None, sorted(mutants)
    assert m.new == new
    mutated = m.apply(FIXTURE)
    assert mutated != FIXTURE and mutated.count("\n") == FIXTURE.count("\n")


def test_a_mutant_changes_only_its_span(mutants):
    m = mutants[f"tiny.c:{line_of('x = x << 1;')}:11:arith_shl_shr"]
    assert m.change == "<< → >>"
    before, after = m.describe(FIXTURE)
    assert (before, after) == ("x = x << 1;", "x = x >> 1;")
    assert m.apply(FIXTURE).replace("x = x >> 1;", "x = x << 1;") == FIXTURE


def test_comments_strings_chars_preprocessor_and_declarations_are_not_mutated(mutants):
    lines = {m.line for m in mutants.values()}
    for text in ("a < b, x + 1", "#define TINY_LIMIT", "#if TINY_LIMIT > 2", "\"a < b && c\"",
                 "char c = '<';", "int32_t tiny(int32_t a"):
        assert line_of(text) not in lines, text
    # the declaration with an initializer is mutated in its expression, never deleted
    decl = line_of("int32_t x = a + 0x1Fu;")
    assert not [m for m in mutants.values() if m.line == decl and m.op == "stmt_del"]
    # the dereference *p and the pointer declarator are not multiplications
    assert not [m for m in mutants.values() if m.op.startswith("arith_mul")]


def test_the_set_is_deterministic_and_sorted():
    a = [m.id for m in mutate.mutants_of("tiny.c", FIXTURE)]
    b = [m.id for m in mutate.mutants_of("tiny.c", FIXTURE)]
    assert a == b and len(a) == len(set(a)) == 21


def test_the_sources_are_lib_and_firmware_without_generated_files():
    files = mutate.source_files(mutate.ROOT)
    assert files and all(f.startswith(("lib/src/", "firmware/src/")) for f in files)
    assert not [f for f in files if "/generated/" in f or not f.endswith(".c")]
    assert "firmware/src/eps_loop.c" in files and "lib/src/sat_lut.c" in files


def test_equivalents_are_parsed_and_stale_entries_found(mutants):
    line = line_of("x = x << 1;")
    text = "\n".join([
        "# a comment line, then a blank one",
        "",
        f"tiny.c:{line}:11:arith_shl_shr | << → >> | a reason",
        f"tiny.c:{line}:14:const_inc | 1 → 3 | the change differs: stale",
        "tiny.c:99:1:stmt_del | x; → (deleted) | no such mutant: stale",
        "other.c:1:1:stmt_del | y; → (deleted) | a file not in the run: neither",
    ])
    entries = mutate.parse_equivalents(text)
    assert [e.lineno for e in entries] == [3, 4, 5, 6]
    assert entries[0].reason == "a reason"
    live, stale = mutate.match_equivalents(list(mutants.values()), entries, ["tiny.c"])
    assert list(live) == [f"tiny.c:{line}:11:arith_shl_shr"]
    assert [e.lineno for e in stale] == [4, 5]
    with pytest.raises(ValueError, match="line 1"):
        mutate.parse_equivalents("tiny.c:1:1:stmt_del | no reason")


def test_the_committed_equivalents_parse_and_name_mutants_of_the_tree():
    entries = mutate.parse_equivalents(mutate.EQUIVALENT_FILE.read_text(encoding="utf-8"))
    assert entries, "tests/mutation/equivalent.txt lists no mutant"
    files = mutate.source_files(mutate.ROOT)
    ms, _ = mutate.enumerate_mutants(mutate.ROOT, files)
    live, stale = mutate.match_equivalents(ms, entries, files)
    assert len(live) == len(entries) - len(stale)
    for e in stale:  # reported, as the driver does, so that the list can be brought up to date
        print(f"stale equivalent: line {e.lineno}: {e.id} {e.change}")


def test_score_counts_timeouts_as_killed_and_leaves_out_stillborn_and_same_code(mutants):
    ms = list(mutants.values())[:5]
    rs = [mutate.Result(ms[0], "killed"), mutate.Result(ms[1], "timeout"),
          mutate.Result(ms[2], "survived"), mutate.Result(ms[3], "stillborn"),
          mutate.Result(ms[4], "same-code")]
    assert mutate.score(rs) == (2, 3, pytest.approx(200 / 3))


def test_preset_options_follow_the_inheritance_of_the_presets(tmp_path):
    plain = mutate.preset_options(mutate.ROOT, mutate.PLAIN_PRESET)
    sanitizer = mutate.preset_options(mutate.ROOT, mutate.SANITIZER_PRESET)
    assert plain[:2] == ["-G", "Ninja"] and sanitizer[:2] == ["-G", "Ninja"]
    assert "-DCMAKE_BUILD_TYPE=RelWithDebInfo" in plain and "-DSAT_BUILD_TESTS=ON" in plain
    assert not any(o.startswith("-DSAT_SANITIZE") for o in plain)
    # host-asan inherits host: its own build type wins, the tests stay on
    assert "-DCMAKE_BUILD_TYPE=Debug" in sanitizer and "-DSAT_SANITIZE=ON" in sanitizer
    assert "-DSAT_BUILD_TESTS=ON" in sanitizer and "-DCMAKE_BUILD_TYPE=RelWithDebInfo" not in sanitizer
    assert plain[-1] == sanitizer[-1] == "-DCMAKE_C_COMPILER_LAUNCHER="
    (tmp_path / "CMakePresets.json").write_text(
        '{"configurePresets": [{"name": "a", "generator": "Make", "cacheVariables": {"X": "1", '
        '"Y": {"type": "BOOL", "value": "ON"}}}, {"name": "b", "inherits": ["a"], '
        '"cacheVariables": {"X": "2"}}]}', encoding="utf-8")
    assert mutate.preset_options(tmp_path, "b") == ["-G", "Make", "-DX=2", "-DY=ON",
                                                    "-DCMAKE_C_COMPILER_LAUNCHER="]
    with pytest.raises(RuntimeError, match="no configure preset 'c'"):
        mutate.preset_options(tmp_path, "c")


class StagedWorker(mutate.Worker):
    """A worker whose build and test stages are scripted: each stage answers from `answers`
    (ok, why) and every call is recorded, with the file the copy holds at that moment."""

    def __init__(self, answers, **flags):
        args = type("Args", (), {"no_pytest": False, "no_sanitizer": False, "verbose": False,
                                 "timeout": 20, **flags})()
        super().__init__(0, pathlib.Path("/nonexistent"), mutate.ROOT, {"f.c": "int x;"}, args)
        self.answers = answers
        self.calls: list[tuple[str, str | None]] = []

    def apply(self, m):
        self.current = m.path
        self.calls.append(("apply", m.path))

    def restore(self):
        self.current = None

    def _stage(self, name):
        self.calls.append((name, self.current))
        return self.answers[name]

    def _ctest(self, build=None, timeout=None):
        return self._stage("ctest")

    def _pytest(self, lib_mutant):
        return self._stage("pytest")

    def _sanitizer(self):
        return self._stage("sanitizer")

    def pytest_baseline(self):
        self.restore()
        self.calls.append(("pytest baseline", self.current))
        self.pytest_ready = True

    def sanitizer_baseline(self):
        self.restore()
        self.calls.append(("sanitizer baseline", self.current))
        self.sanitizer_ready = True


OK = (True, "")


@pytest.mark.parametrize("answers,flags,status,by,stages", [
    ({"ctest": (False, "ctest: test_sat_lut")}, {}, "killed", "ctest: test_sat_lut", ["ctest"]),
    ({"ctest": OK, "pytest": (False, "pytest: t.py::x")}, {}, "killed", "pytest: t.py::x",
     ["ctest", "pytest"]),
    ({"ctest": OK, "pytest": OK, "sanitizer": (False, "sanitizer: ctest: test_eps_xcp")}, {},
     "killed", "sanitizer: ctest: test_eps_xcp", ["ctest", "pytest", "sanitizer"]),
    ({"ctest": OK, "pytest": OK, "sanitizer": (False, "sanitizer: timeout: test_eps_loop")}, {},
     "timeout", "sanitizer: timeout: test_eps_loop", ["ctest", "pytest", "sanitizer"]),
    ({"ctest": OK, "pytest": OK, "sanitizer": OK}, {}, "survived", "",
     ["ctest", "pytest", "sanitizer"]),
    ({"ctest": OK, "sanitizer": (False, "sanitizer: ctest: x")}, {"no_pytest": True}, "killed",
     "sanitizer: ctest: x", ["ctest", "sanitizer"]),
    ({"ctest": OK, "pytest": OK}, {"no_sanitizer": True}, "survived", "", ["ctest", "pytest"]),
])
def test_a_survivor_goes_through_ctest_pytest_and_the_sanitizer_build(mutants, answers, flags,
                                                                      status, by, stages):
    m = dataclasses.replace(next(iter(mutants.values())), path="f.c")
    w = StagedWorker(answers, **flags)
    w.pytest_ready = w.sanitizer_ready = True
    w.current = "f.c"
    assert w.judge(m) == (status, by)
    assert [c[0] for c in w.calls] == stages


def test_each_stage_judges_the_mutant_after_its_baseline_ran_on_the_unmutated_copy(mutants):
    m = dataclasses.replace(next(iter(mutants.values())), path="f.c")
    w = StagedWorker({"ctest": OK, "pytest": OK, "sanitizer": OK})
    w.current = "f.c"
    assert w.judge(m) == ("survived", "")
    assert w.calls == [("ctest", "f.c"), ("pytest baseline", None), ("apply", "f.c"),
                       ("pytest", "f.c"), ("sanitizer baseline", None), ("apply", "f.c"),
                       ("sanitizer", "f.c")]
