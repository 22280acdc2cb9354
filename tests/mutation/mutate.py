"""Mutation testing of lib/src/*.c and firmware/src/*.c (tests/mutation/run is the entry point).

Every mutant is one small change of one source file: a relational operator swapped, an
arithmetic operator swapped, an integer literal +1 or -1, && and || swapped, a ! removed, a
whole simple statement deleted, or an if's condition forced to 1 or 0. Comments, string and
character literals, preprocessor lines and the generated sources (*/src/generated/) are never
mutated. The set is enumerated deterministically; a mutant's id is FILE:LINE:COL:OPERATOR.

Each worker has a private copy of the tree and one configured build directory (the host
preset's options, no compiler launcher): a mutant is written over that copy's file, the ctest
suites are rebuilt incrementally and run with a per-test timeout, and a mutant that survives
them runs the pytest suites that load the C libraries (libsat_py.so, libeps_py.so) built from
the mutated copy; one that survives those too is built once more with the host-asan preset's
options (AddressSanitizer and UBSan) and runs the ctest suites there, so that a mutant whose
only effect is a buffer overrun or an undefined shift is killed by the sanitizer. A mutant that
does not compile is stillborn and left out of the score, and so are the mutants of
tests/mutation/equivalent.txt (no test can observe them: the file says why). The checkout's own
files are only read.
"""
from __future__ import annotations

import argparse
import dataclasses
import fnmatch
import json
import os
import pathlib
import queue
import random
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
SOURCE_GLOBS = ("lib/src/*.c", "firmware/src/*.c")
EQUIVALENT_FILE = ROOT / "tests" / "mutation" / "equivalent.txt"
# the score below which the run fails; ./tests/run's seeded sample uses this default
DEFAULT_FLOOR = 95.0
# the ctest suites of a mutant: the cmocka unit and firmware suites
CTEST_REGEX = "^test_(sat|eps)_"
# the builds of a mutant: CMakePresets.json's configure presets of these names
PLAIN_PRESET = "host"
SANITIZER_PRESET = "host-asan"
# a sanitizer build's suites run slower: their timeout is this many times --timeout
SANITIZER_SLOWDOWN = 3
COPY_IGNORE = shutil.ignore_patterns(".git", "build", ".venv", "__pycache__", ".pytest_cache",
                                     "*.pyc", "*.egg-info", "*.so")

# ------------------------------------------------------------------------------------------
# tokenizer

TOKEN_RE = re.compile(r"""
    (?P<newline>\n)
  | (?P<ws>[ \t\r\f\v]+|\\\n)
  | (?P<comment>//[^\n]*|/\*.*?\*/)
  | (?P<string>"(?:\\.|[^"\\\n])*")
  | (?P<char>'(?:\\.|[^'\\\n])*')
  | (?P<number>\.?\d(?:[eEpP][+-]|[\w.])*)
  | (?P<ident>[A-Za-z_]\w*)
  | (?P<punct><<=|>>=|->|\+\+|--|<<|>>|<=|>=|==|!=|&&|\|\||\+=|-=|\*=|/=|%=|&=|\|=|\^=|\#\#
               |[-+*/%<>=!&|^~?:;,.(){}\[\]\#])
""", re.X | re.S)

INT_RE = re.compile(r"(0[xX][0-9a-fA-F]+|0[0-7]*|[1-9][0-9]*)"
                    r"((?:[uU](?:ll|LL|l|L)?)|(?:(?:ll|LL|l|L)[uU]?))?\Z")

KEYWORDS = {
    "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
    "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
    "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
    "union", "unsigned", "void", "volatile", "while", "_Bool",
}
DECL_START = {"const", "static", "volatile", "unsigned", "signed", "int", "char", "short", "long",
              "void", "struct", "enum", "union", "_Bool", "bool", "float", "double", "register",
              "extern", "typedef", "auto", "inline"}


@dataclasses.dataclass(frozen=True)
class Token:
    kind: str  # number, ident, punct
    text: str
    start: int  # offset in the file
    end: int
    line: int  # 1-based
    col: int  # 1-based


def tokenize(src: str) -> list[Token]:
    """The C tokens of src outside comments, preprocessor lines, strings and characters
    (those last two are kept as tokens of kind string/char so that nothing is mutated in
    them, but they take part in the statement structure)."""
    tokens: list[Token] = []
    pos, line, line_start = 0, 1, 0
    at_line_start = True
    n = len(src)
    while pos < n:
        m = TOKEN_RE.match(src, pos)
        if m is None:
            raise ValueError(f"line {line}: cannot tokenize {src[pos:pos + 20]!r}")
        kind = m.lastgroup
        text = m.group()
        if kind == "punct" and text == "#" and at_line_start:
            # a preprocessor line, with its continuations and comments: skipped whole
            end = pos
            while end < n and src[end] != "\n":
                if src.startswith("\\\n", end):
                    end += 2
                    line += 1
                    line_start = end
                elif src.startswith("/*", end):
                    close = src.index("*/", end + 2) + 2
                    line += src.count("\n", end, close)
                    if "\n" in src[end:close]:
                        line_start = src.rindex("\n", end, close) + 1
                    end = close
                else:
                    end += 1
            pos = end
            continue
        if kind == "newline":
            line += 1
            line_start = m.end()
            at_line_start = True
        elif kind in ("ws", "comment"):
            nl = text.count("\n")
            if nl:
                line += nl
                line_start = pos + text.rindex("\n") + 1
        else:
            tokens.append(Token(kind, text, pos, m.end(), line, pos - line_start + 1))
            at_line_start = False
        pos = m.end()
    return tokens


# ------------------------------------------------------------------------------------------
# mutants


@dataclasses.dataclass(frozen=True)
class Mutant:
    path: str  # relative to the root
    line: int
    col: int
    op: str
    start: int  # the replaced span of the file
    end: int
    new: str
    original: str  # the replaced text, whitespace collapsed

    @property
    def id(self) -> str:
        return f"{self.path}:{self.line}:{self.col}:{self.op}"

    @property
    def change(self) -> str:
        return f"{self.original} → {self.new if self.new else '(deleted)'}"

    def apply(self, src: str) -> str:
        return src[:self.start] + self.new + src[self.end:]

    def describe(self, src: str) -> tuple[str, str]:
        """The source lines of the span before and after the change, each on one line."""
        lo = src.rfind("\n", 0, self.start) + 1
        hi = src.find("\n", self.end)
        hi = len(src) if hi < 0 else hi
        before = " ".join(src[lo:hi].split())
        after = " ".join((src[lo:self.start] + self.new + src[self.end:hi]).split())
        return before, after or "(deleted)"


REL_SWAPS = {"<": ("<=", ">="), "<=": ("<", ">"), ">": (">=", "<="), ">=": (">", "<"),
             "==": ("!=",), "!=": ("==",)}
REL_NAMES = {"<": "lt", "<=": "le", ">": "gt", ">=": "ge", "==": "eq", "!=": "ne"}
ARITH_SWAPS = {"+": "-", "-": "+", "*": "/", "/": "*", "<<": ">>", ">>": "<<",
               "+=": "-=", "-=": "+=", "*=": "/=", "/=": "*=", "<<=": ">>=", ">>=": "<<="}
ARITH_NAMES = {"+": "add", "-": "sub", "*": "mul", "/": "div", "<<": "shl", ">>": "shr",
               "+=": "add_assign", "-=": "sub_assign", "*=": "mul_assign", "/=": "div_assign",
               "<<=": "shl_assign", ">>=": "shr_assign"}


def _is_type_name(tok: Token) -> bool:
    return tok.kind == "ident" and (tok.text in DECL_START or tok.text.endswith("_t"))


def _is_operand_end(tok: Token | None) -> bool:
    """Whether tok can end an operand (so that a following + - * is binary)."""
    if tok is None:
        return False
    if tok.kind in ("number", "string", "char"):
        return True
    if tok.kind == "ident":
        return tok.text not in KEYWORDS
    return tok.text in (")", "]", "++", "--")


def _match(tokens: list[Token], i: int) -> int:
    """The index of the bracket closing tokens[i]."""
    pairs = {"(": ")", "[": "]", "{": "}"}
    open_, close = tokens[i].text, pairs[tokens[i].text]
    depth = 0
    for j in range(i, len(tokens)):
        if tokens[j].text == open_:
            depth += 1
        elif tokens[j].text == close:
            depth -= 1
            if depth == 0:
                return j
    raise ValueError(f"line {tokens[i].line}: unbalanced {open_}")


class _Statements:
    """The simple statements and the if conditions of the function bodies of a file."""

    def __init__(self, tokens: list[Token]):
        self.t = tokens
        self.simple: list[tuple[int, int]] = []  # token index of the first token, of the ';'
        self.ifs: list[tuple[int, int, int]] = []  # if, '(' and ')' token indices
        i = 0
        while i < len(tokens):
            tok = tokens[i]
            if tok.text == "{":
                close = _match(tokens, i)
                if i > 0 and tokens[i - 1].text == ")":
                    self._block(i)  # a function body
                i = close + 1
            elif tok.text in ("(", "["):
                i = _match(tokens, i) + 1
            else:
                i += 1

    def _block(self, i: int) -> int:
        i += 1
        while self.t[i].text != "}":
            i = self._stmt(i)
        return i + 1

    def _stmt(self, i: int) -> int:
        t = self.t
        w = t[i].text
        if w == "{":
            return self._block(i)
        if w in ("if", "while", "switch", "for"):
            close = _match(t, i + 1)
            if w == "if":
                self.ifs.append((i, i + 1, close))
            j = self._stmt(close + 1)
            if w == "if" and j < len(t) and t[j].text == "else":
                j = self._stmt(j + 1)
            return j
        if w == "do":
            j = self._stmt(i + 1)  # then while ( ... ) ;
            return _match(t, j + 1) + 2
        if w in ("case", "default"):
            j = i
            while t[j].text != ":":
                j += 1
            return j + 1
        if w == ";":
            return i + 1
        j = i
        while t[j].text != ";":
            j = _match(t, j) + 1 if t[j].text in ("(", "[", "{") else j + 1
        if not self._is_declaration(i):
            self.simple.append((i, j))
        return j + 1

    def _is_declaration(self, i: int) -> bool:
        a, b = self.t[i], self.t[i + 1]
        if a.kind == "ident" and a.text in DECL_START:
            return True
        if a.kind == "ident" and a.text not in KEYWORDS and b.kind == "ident":
            return True  # T name
        return a.kind == "ident" and b.text == "*" and _is_type_name(a)  # T *name


def mutants_of(path: str, src: str) -> list[Mutant]:
    """Every mutant of one source file, in the order of the file."""
    tokens = tokenize(src)
    out: list[Mutant] = []

    def add(tok: Token, op: str, start: int, end: int, new: str) -> None:
        out.append(Mutant(path, tok.line, tok.col, op, start, end, new,
                          " ".join(src[start:end].split())))

    structure = _Statements(tokens)
    in_body = [False] * len(tokens)
    for i, tok in enumerate(tokens):  # function bodies: the only places mutated
        if tok.text == "{" and i > 0 and tokens[i - 1].text == ")":
            close = _match(tokens, i)
            for k in range(i, close + 1):
                in_body[k] = True
    for i, tok in enumerate(tokens):
        if not in_body[i]:
            continue
        prev = tokens[i - 1] if i > 0 else None
        text = tok.text
        if tok.kind == "punct":
            if text in REL_SWAPS:
                for new in REL_SWAPS[text]:
                    add(tok, f"rel_{REL_NAMES[text]}_{REL_NAMES[new]}", tok.start, tok.end, new)
            elif text in ARITH_SWAPS:
                binary = text not in ("+", "-", "*") or _is_operand_end(prev)
                if text == "*" and prev is not None and _is_type_name(prev):
                    binary = False  # a pointer declarator
                if binary:
                    new = ARITH_SWAPS[text]
                    add(tok, f"arith_{ARITH_NAMES[text]}_{ARITH_NAMES[new]}", tok.start,
                        tok.end, new)
            elif text in ("&&", "||"):
                new = "||" if text == "&&" else "&&"
                add(tok, "bool_and_or" if text == "&&" else "bool_or_and", tok.start, tok.end, new)
            elif text == "!":
                add(tok, "bool_not_del", tok.start, tok.end, "")
        elif tok.kind == "number":
            m = INT_RE.match(text)
            if m is None:
                continue
            digits, suffix = m.group(1), m.group(2) or ""
            value = int(digits, 0) if not (len(digits) > 1 and digits[0] == "0"
                                          and digits[1] not in "xX") else int(digits, 8)

            def fmt(v: int, digits: str = digits, suffix: str = suffix) -> str:
                if digits[:2] in ("0x", "0X"):
                    return f"0x{v:X}{suffix}"
                if len(digits) > 1 and digits[0] == "0":
                    return f"0{v:o}{suffix}"
                return f"{v}{suffix}"

            add(tok, "const_inc", tok.start, tok.end, fmt(value + 1))
            if value > 0:
                add(tok, "const_dec", tok.start, tok.end, fmt(value - 1))
    for first, semi in structure.simple:
        if in_body[first]:
            add(tokens[first], "stmt_del", tokens[first].start, tokens[semi].end, "")
    for kw, open_, close in structure.ifs:
        if in_body[kw]:
            lo, hi = tokens[open_].end, tokens[close].start
            add(tokens[kw], "if_true", lo, hi, "1")
            add(tokens[kw], "if_false", lo, hi, "0")
    out.sort(key=lambda mu: (mu.line, mu.col, mu.op))
    return out


def source_files(root: pathlib.Path, patterns: list[str] | None = None) -> list[str]:
    files = sorted({p.relative_to(root).as_posix() for g in SOURCE_GLOBS for p in root.glob(g)})
    if patterns:
        files = [f for f in files if any(fnmatch.fnmatch(f, p) or p in f for p in patterns)]
    return files


def enumerate_mutants(root: pathlib.Path, files: list[str]) -> tuple[list[Mutant], dict[str, str]]:
    sources = {f: (root / f).read_text(encoding="utf-8") for f in files}
    mutants = [m for f in files for m in mutants_of(f, sources[f])]
    return mutants, sources


# ------------------------------------------------------------------------------------------
# equivalent mutants


@dataclasses.dataclass(frozen=True)
class Equivalent:
    id: str
    change: str
    reason: str
    lineno: int


def parse_equivalents(text: str) -> list[Equivalent]:
    """Lines `ID | CHANGE | REASON`; # starts a comment line, blank lines are ignored."""
    out = []
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        parts = [p.strip() for p in line.split(" | ", 2)]
        if len(parts) != 3 or not all(parts):
            raise ValueError(f"line {n}: expected `ID | CHANGE | REASON`: {raw!r}")
        out.append(Equivalent(parts[0], parts[1], parts[2], n))
    return out


def match_equivalents(mutants: list[Mutant], entries: list[Equivalent],
                      files: list[str]) -> tuple[dict[str, Equivalent], list[Equivalent]]:
    """The entries that name a mutant of the set (same id, same change), and the stale ones:
    of a file in the set, but no such mutant any more."""
    by_id = {m.id: m for m in mutants}
    live: dict[str, Equivalent] = {}
    stale = []
    for e in entries:
        m = by_id.get(e.id)
        if m is not None and m.change == e.change:
            live[e.id] = e
        elif e.id.split(":", 1)[0] in files:
            stale.append(e)
    return live, stale


# ------------------------------------------------------------------------------------------
# running


def preset_options(root: pathlib.Path, name: str) -> list[str]:
    """The cmake options of configure preset `name` of root/CMakePresets.json: its generator
    and cache variables, those it inherits included (its own win), and no compiler launcher."""
    presets = {p["name"]: p for p in json.loads(
        (root / "CMakePresets.json").read_text(encoding="utf-8"))["configurePresets"]}
    if name not in presets:
        raise RuntimeError(f"CMakePresets.json has no configure preset {name!r}")
    chain = []
    p = presets[name]
    while True:
        chain.append(p)
        parent = p.get("inherits")
        if parent is None:
            break
        if isinstance(parent, list):
            if len(parent) != 1:
                raise RuntimeError(f"preset {p['name']!r}: more than one parent")
            parent = parent[0]
        p = presets[parent]
    generator = next((q["generator"] for q in chain if "generator" in q), None)
    cache: dict[str, str] = {}
    for q in reversed(chain):
        for k, v in q.get("cacheVariables", {}).items():
            cache[k] = v["value"] if isinstance(v, dict) else str(v)
    cache["CMAKE_C_COMPILER_LAUNCHER"] = ""
    out = ["-G", generator] if generator else []
    return out + [f"-D{k}={v}" for k, v in cache.items()]


@dataclasses.dataclass
class Result:
    mutant: Mutant
    status: str  # killed, timeout, survived, stillborn
    by: str = ""
    seconds: float = 0.0


def _run(cmd, cwd=None, env=None, timeout=None):
    try:
        p = subprocess.run(cmd, cwd=cwd, env=env, timeout=timeout, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, errors="replace")
        return p.returncode, p.stdout
    except subprocess.TimeoutExpired as e:
        out = e.stdout or ""
        return None, out if isinstance(out, str) else out.decode(errors="replace")


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["CCACHE_DISABLE"] = "1"
    env.pop("CMAKE_C_COMPILER_LAUNCHER", None)
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    return env


def pytest_suites(root: pathlib.Path) -> tuple[list[str], list[str]]:
    """The pytest files that load the C libraries: (those that load libeps_py.so, those that
    load only libsat_py.so), by what they use: sat_tools.sim.eps_py.EpsLib / $EPS_PY_LIB, the clib
    fixture / $SAT_PY_LIB / sat-compare. The install tests (marker install) are left out."""
    eps, sat = [], []
    for p in sorted((root / "tests" / "python").rglob("test_*.py")):
        text = p.read_text(encoding="utf-8")
        if "pytest.mark.install" in text:
            continue
        rel = p.relative_to(root).as_posix()
        if re.search(r"\bEpsLib\b|\bEPS_PY_LIB\b", text):
            eps.append(rel)
        elif re.search(r"\bclib\b|\bSAT_PY_LIB\b|sat-compare", text):
            sat.append(rel)
    return eps, sat


class Worker:
    def __init__(self, n: int, base: pathlib.Path, root: pathlib.Path, sources: dict[str, str],
                 args):
        self.n = n
        self.src = base / f"w{n}" / "src"
        self.build = base / f"w{n}" / "build"
        self.san_build = base / f"w{n}" / "build-san"
        self.root = root
        self.sources = sources
        self.args = args
        self.current: str | None = None  # the file of the copy that holds a mutant
        self.targets: list[str] = []
        self.pytest_ready = False
        self.sanitizer_ready = False
        self.objects: dict[str, bytes] = {}  # the unmutated object code of each source

    def log(self, msg: str) -> None:
        if self.args.verbose:
            print(f"[w{self.n}] {msg}", flush=True)

    def prepare(self) -> None:
        if self.src.exists():
            shutil.rmtree(self.src)
        shutil.copytree(self.root, self.src, ignore=COPY_IGNORE, symlinks=True)
        for f, text in self.sources.items():  # the sources as enumerated
            (self.src / f).write_text(text, encoding="utf-8")
        env = _env()
        rc, out = _run(["cmake", "-S", str(self.src), "-B", str(self.build),
                        *preset_options(self.src, PLAIN_PRESET)], env=env, timeout=600)
        if rc != 0:
            raise RuntimeError(f"configure failed:\n{out}")
        rc, out = self._build(["all"], timeout=1200)
        if rc != 0:
            raise RuntimeError(f"the unmutated build failed:\n{out}")
        rc, out = _run(["ctest", "--test-dir", str(self.build), "-R", CTEST_REGEX,
                        "--show-only=json-v1"], env=env, timeout=120)
        if rc != 0:
            raise RuntimeError(f"ctest --show-only failed:\n{out}")
        info = json.loads(out[out.index("{"):])
        # the executables of the suites (each a target of the same name)
        self.targets = sorted({pathlib.Path(t["command"][0]).name for t in info["tests"]})
        if not self.targets:
            raise RuntimeError(f"no ctest suite matches {CTEST_REGEX}")
        ok, why = self._ctest()
        if not ok:
            raise RuntimeError(f"the unmutated tree fails its tests ({why})")
        for f in self.sources:
            self.objects[f] = self._object(f)

    def _object(self, path: str) -> bytes:
        """The object code of a source as the libraries sat and eps_core compile it."""
        objs = sorted(p for lib in ("sat.dir", "eps_core.dir")
                      for p in self.build.glob(f"**/CMakeFiles/{lib}/{path.split('/', 1)[1]}.o"))
        if not objs:
            raise RuntimeError(f"no object file of {path} in {self.build}")
        return b"".join(o.read_bytes() for o in objs)

    def _build(self, targets, timeout=None, build=None):
        return _run(["cmake", "--build", str(build or self.build), "--target", *targets],
                    env=_env(), timeout=timeout or self.args.build_timeout)

    def _ctest(self, build=None, timeout=None) -> tuple[bool, str]:
        per_suite = timeout or self.args.timeout
        rc, out = _run(["ctest", "--test-dir", str(build or self.build), "-R", CTEST_REGEX,
                        "--stop-on-failure", "--timeout", str(per_suite)],
                       env=_env(), timeout=per_suite * 40)
        if rc == 0:
            return True, ""
        if rc is None:
            return False, "timeout: ctest"
        m = re.search(r"Test\s+#\d+: (\S+) \.+\s*\*+\s*(\w+)", out)
        if m is None:
            return False, "ctest: failed"
        if m.group(2) == "Timeout":
            return False, f"timeout: {m.group(1)}"
        return False, f"ctest: {m.group(1)}"

    def _pytest(self, lib_mutant: bool) -> tuple[bool, str]:
        rc, out = self._build(["sat_py", "eps_py"], timeout=self.args.build_timeout)
        if rc != 0:
            return False, "build of sat_py/eps_py failed"
        eps, sat = pytest_suites(self.src)
        files = sat + eps if lib_mutant else eps
        if not files:
            return True, ""
        env = _env()
        env["SAT_PY_LIB"] = str(self.build / "host_tools" / "libsat_py.so")
        env["EPS_PY_LIB"] = str(self.build / "firmware" / "libeps_py.so")
        env["PYTHONPATH"] = os.pathsep.join([str(self.src / "host_tools"),
                                             env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
        cmd = [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
               "--timeout", str(self.args.pytest_timeout), *files]
        rc, out = _run(cmd, cwd=self.src, env=env, timeout=self.args.pytest_timeout * 2)
        if rc == 0:
            return True, ""
        if rc is None or "Timeout" in out:
            return False, "timeout: pytest"
        m = re.search(r"^(?:FAILED|ERROR) (\S+)", out, re.M)
        return False, f"pytest: {m.group(1) if m else f'failed (rc {rc})'}"

    def sanitizer_baseline(self) -> None:
        """Configures the sanitizer build; its suites must pass on the unmutated sources."""
        saved = self.current
        self.restore()
        rc, out = _run(["cmake", "-S", str(self.src), "-B", str(self.san_build),
                        *preset_options(self.src, SANITIZER_PRESET)], env=_env(), timeout=600)
        if rc != 0:
            raise RuntimeError(f"configure of the sanitizer build failed:\n{out}")
        rc, out = self._build(self.targets, timeout=1200, build=self.san_build)
        if rc != 0:
            raise RuntimeError(f"the unmutated sanitizer build failed:\n{out}")
        ok, why = self._sanitized_ctest()
        if not ok:
            raise RuntimeError(f"the unmutated tree fails its tests under the sanitizers ({why})")
        self.sanitizer_ready = True
        if saved is not None:
            self.current = None  # the next run() writes its own mutant

    def _sanitized_ctest(self) -> tuple[bool, str]:
        return self._ctest(build=self.san_build, timeout=self.args.timeout * SANITIZER_SLOWDOWN)

    def _sanitizer(self) -> tuple[bool, str]:
        """The mutant of the copy built with the sanitizers, its ctest suites run."""
        rc, _ = self._build(self.targets, build=self.san_build)
        if rc != 0:
            return False, "sanitizer build failed"
        ok, why = self._sanitized_ctest()
        return ok, ("" if ok else f"sanitizer: {why}")

    def _write(self, path: str, text: str) -> None:
        p = self.src / path
        p.write_text(text, encoding="utf-8")
        now = time.time_ns()
        os.utime(p, ns=(now, now))

    def apply(self, m: Mutant) -> None:
        """The copy holds mutant m (and no other)."""
        if self.current is not None and self.current != m.path:
            self.restore()
        self._write(m.path, m.apply(self.sources[m.path]))
        self.current = m.path

    def restore(self) -> None:
        if self.current is not None:
            self._write(self.current, self.sources[self.current])
            self.current = None

    def run(self, m: Mutant) -> Result:
        t0 = time.monotonic()
        self.apply(m)
        rc, out = self._build(self.targets)
        if rc != 0:
            status, by = ("stillborn", "does not compile") if rc is not None else ("stillborn",
                                                                                   "build timeout")
        elif self._object(m.path) == self.objects[m.path]:
            # trivially equivalent: the compiler made the same code of it (a branch of #if
            # that the host does not compile, a change it folds away)
            status, by = "same-code", "the same object code"
        else:
            status, by = self.judge(m)
        return Result(m, status, by, time.monotonic() - t0)

    def judge(self, m: Mutant) -> tuple[str, str]:
        """The status of a mutant that compiled to new code, and what killed it: the ctest
        suites, then (unless --no-pytest) the pytest suites, then (unless --no-sanitizer) the
        ctest suites of the sanitizer build."""
        ok, by = self._ctest()
        if ok and not self.args.no_pytest:
            if not self.pytest_ready:
                self.pytest_baseline()
                self.apply(m)  # the baseline ran on the unmutated sources
            ok, by = self._pytest(m.path.startswith("lib/"))
        if ok and not self.args.no_sanitizer:
            if not self.sanitizer_ready:
                self.sanitizer_baseline()
                self.apply(m)
            ok, by = self._sanitizer()
        if ok:
            return "survived", ""
        return ("timeout" if by.startswith(("timeout", "sanitizer: timeout")) else "killed"), by

    def pytest_baseline(self) -> None:
        """The pytest suites must pass on the unmutated sources before they judge a mutant."""
        saved = self.current
        self.restore()
        ok, why = self._pytest(True)
        if not ok:
            raise RuntimeError(f"the unmutated tree fails the pytest suites ({why})")
        self.pytest_ready = True
        if saved is not None:
            self.current = None  # the next run() writes its own mutant


def run_mutants(mutants: list[Mutant], sources: dict[str, str], args) -> list[Result]:
    base = pathlib.Path(args.workdir) if args.workdir else pathlib.Path(
        tempfile.mkdtemp(prefix="mut-", dir=args.tmp))
    base.mkdir(parents=True, exist_ok=True)
    jobs = max(1, min(args.jobs, len(mutants)))
    workers = [Worker(n, base, ROOT, sources, args) for n in range(jobs)]
    errors: list[BaseException] = []

    def prep(w: Worker) -> None:
        try:
            w.prepare()
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=prep, args=(w,)) for w in workers]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        if not args.workdir and not args.keep:
            shutil.rmtree(base, ignore_errors=True)
        raise errors[0]
    q: queue.Queue[Mutant] = queue.Queue()
    for m in mutants:
        q.put(m)
    results: list[Result] = []
    lock = threading.Lock()
    # every result as it comes, one JSON object a line (with --json: PATH.jsonl)
    stream = open(f"{args.json}.jsonl", "w", encoding="utf-8") if args.json else None
    done = [0]

    def work(w: Worker) -> None:
        try:
            while True:
                try:
                    m = q.get_nowait()
                except queue.Empty:
                    break
                r = w.run(m)
                with lock:
                    results.append(r)
                    done[0] += 1
                    if stream is not None:
                        stream.write(json.dumps({"id": m.id, "change": m.change, "status": r.status,
                                                 "by": r.by, "seconds": round(r.seconds, 2)},
                                                ensure_ascii=False) + "\n")
                        stream.flush()
                    if args.progress and (done[0] % args.progress == 0 or done[0] == len(mutants)):
                        print(f"  {done[0]}/{len(mutants)} mutants", flush=True)
                    if r.status == "survived" and not args.quiet:
                        print(f"  survived: {m.id}  {m.change}", flush=True)
            w.restore()
        except BaseException as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(w,)) for w in workers]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if stream is not None:
        stream.close()
    if not args.workdir and not args.keep:
        shutil.rmtree(base, ignore_errors=True)
    if errors:
        raise errors[0]
    order = {m.id: k for k, m in enumerate(mutants)}
    results.sort(key=lambda r: order[r.mutant.id])
    return results


# ------------------------------------------------------------------------------------------
# report


def score(results: list[Result]) -> tuple[int, int, float]:
    killed = sum(r.status in ("killed", "timeout") for r in results)
    counted = sum(r.status in ("killed", "timeout", "survived") for r in results)
    return killed, counted, (100.0 * killed / counted) if counted else 100.0


def report(results: list[Result], sources: dict[str, str], files: list[str], n_equivalent: dict,
           stale: list[Equivalent], floor: float, out=sys.stdout) -> float:
    p = lambda *a: print(*a, file=out)  # noqa: E731
    p("\nmutation score per file: killed (timeouts included) / mutants that compiled to new code, "
      "the equivalents of\ntests/mutation/equivalent.txt left out (mutants: those run; same-code: "
      "compiled to the unmutated object code)")
    kinds = ("stillborn", "same-code", "killed", "timeout", "survived")

    def row(name: str, rs: list[Result], n_eq: int) -> None:
        n = {k: sum(r.status == k for r in rs) for k in kinds}
        p(f"  {name:28} {len(rs):7d} {n['stillborn']:9d} {n['same-code']:9d} {n_eq:5d} "
          f"{n['killed']:6d} {n['timeout']:7d} {n['survived']:8d} {score(rs)[2]:6.1f}%")

    p(f"  {'file':28} {'mutants':>7} {'stillborn':>9} {'same-code':>9} {'equiv':>5} {'killed':>6} "
      f"{'timeout':>7} {'survived':>8} {'score':>7}")
    for f in files:
        rs = [r for r in results if r.mutant.path == f]
        if rs or n_equivalent.get(f):
            row(f, rs, n_equivalent.get(f, 0))
    row("all", results, sum(n_equivalent.values()))
    k, c, s = score(results)
    survivors = [r for r in results if r.status == "survived"]
    if survivors:
        p(f"\nsurvivors ({len(survivors)}):")
        for r in survivors:
            before, after = r.mutant.describe(sources[r.mutant.path])
            p(f"  {r.mutant.path}:{r.mutant.line}: {before} → {after}   [{r.mutant.op}]")
    by_sanitizer = [r for r in results if r.by.startswith("sanitizer:")]
    if by_sanitizer:
        p(f"\nkilled only by the sanitizer build ({len(by_sanitizer)}):")
        for r in by_sanitizer:
            before, after = r.mutant.describe(sources[r.mutant.path])
            p(f"  {r.mutant.path}:{r.mutant.line}: {before} → {after}   [{r.mutant.op}]  "
              f"({r.by.split(': ', 1)[1]})")
    for e in stale:
        p(f"stale equivalent (tests/mutation/equivalent.txt:{e.lineno}): {e.id} {e.change}: "
          f"no such mutant any more")
    verdict = "ok" if s >= floor else "BELOW THE FLOOR"
    p(f"\nmutation: {k} of {c} killed ({s:.1f} %), floor {floor:g} %: {verdict}")
    return s


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="tests/mutation/run", description=__doc__.split("\n\n")[0])
    ap.add_argument("--sample", type=int, help="a seeded sample of N mutants (of the set less "
                    "the equivalents) instead of all")
    ap.add_argument("--seed", type=int, default=1, help="the sample's seed (default 1)")
    ap.add_argument("--jobs", "-j", type=int, default=os.cpu_count() or 1,
                    help="workers, each with its own copy and build (default: the cores)")
    ap.add_argument("--file", action="append", metavar="PATTERN",
                    help="only the files matching PATTERN (glob or substring; repeatable)")
    ap.add_argument("--id", action="append", metavar="ID", help="only this mutant (repeatable)")
    ap.add_argument("--floor", type=float, default=DEFAULT_FLOOR,
                    help=f"fail below this score in %% (default {DEFAULT_FLOOR:g})")
    ap.add_argument("--timeout", type=int, default=20,
                    help="seconds per ctest suite and mutant (default 20)")
    ap.add_argument("--pytest-timeout", type=int, default=300,
                    help="seconds of one pytest test (default 300)")
    ap.add_argument("--build-timeout", type=int, default=300, help=argparse.SUPPRESS)
    ap.add_argument("--no-pytest", action="store_true",
                    help="judge by the ctest suites alone (survivors are not run under pytest)")
    ap.add_argument("--no-sanitizer", action="store_true",
                    help="do not run a survivor's ctest suites once more in a build with "
                    "AddressSanitizer and UBSan (the host-asan preset)")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--json", metavar="PATH", help="write every result to PATH")
    ap.add_argument("--workdir", help="the workers' copies and builds (kept; default: a new "
                    "temporary folder, removed at the end)")
    ap.add_argument("--tmp", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--keep", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--progress", type=int, default=0, metavar="N",
                    help="print progress every N mutants")
    ap.add_argument("--quiet", "-q", action="store_true", help="no line per survivor while running")
    ap.add_argument("--verbose", "-v", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)

    t0 = time.monotonic()
    files = source_files(ROOT, args.file)
    if not files:
        print("mutation: no source file matches", file=sys.stderr)
        return 2
    mutants, sources = enumerate_mutants(ROOT, files)
    try:
        entries = parse_equivalents(EQUIVALENT_FILE.read_text(encoding="utf-8")
                                    if EQUIVALENT_FILE.exists() else "")
    except ValueError as e:
        print(f"mutation: {EQUIVALENT_FILE.relative_to(ROOT)}: {e}", file=sys.stderr)
        return 2
    live, stale = match_equivalents(mutants, entries, files)
    if args.list:
        for m in mutants:
            print(f"{m.id}  {m.change}{'  [equivalent]' if m.id in live else ''}")
        print(f"{len(mutants)} mutants in {len(files)} files, {len(live)} equivalent")
        return 0
    candidates = [m for m in mutants if m.id not in live]
    if args.id:
        wanted = set(args.id)
        unknown = wanted - {m.id for m in mutants}
        if unknown:
            print(f"mutation: no such mutant: {', '.join(sorted(unknown))}", file=sys.stderr)
            return 2
        candidates = [m for m in mutants if m.id in wanted]
    if args.sample is not None and args.sample < len(candidates):
        picked = set(random.Random(args.seed).sample(range(len(candidates)), args.sample))
        candidates = [m for k, m in enumerate(candidates) if k in picked]
    n_eq: dict[str, int] = {}
    if args.sample is None and not args.id:
        for e in live.values():
            f = e.id.split(":", 1)[0]
            n_eq[f] = n_eq.get(f, 0) + 1
    what = (f"a sample of {len(candidates)} (seed {args.seed})" if args.sample is not None
            else f"{len(candidates)}")
    print(f"mutation: {what} of {len(mutants)} mutants of {len(files)} files "
          f"({len(live)} equivalent left out), {args.jobs} worker(s)", flush=True)
    try:
        results = run_mutants(candidates, sources, args)
    except RuntimeError as e:
        print(f"mutation: {e}", file=sys.stderr)
        return 2
    s = report(results, sources, files, n_eq, stale, args.floor)
    elapsed = time.monotonic() - t0
    print(f"mutation: {len(results)} mutants in {elapsed:.0f} s")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(
            [{"id": r.mutant.id, "change": r.mutant.change, "status": r.status, "by": r.by,
              "seconds": round(r.seconds, 2)} for r in results], indent=1, ensure_ascii=False))
    return 0 if s >= args.floor else 1


if __name__ == "__main__":
    sys.exit(main())
