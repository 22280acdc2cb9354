#!/usr/bin/env python3
"""The MISRA deviations file (tests/static/misra-deviations.txt) for tests/static/run.

  misra_deviations.py suppressions DEVIATIONS ROOT FILES OUT
      checks the file (format, rule category, every location names checked files or an
      existing function) and writes the cppcheck suppressions list OUT.
  misra_deviations.py report DEVIATIONS ROOT FILES RAW GATED
      RAW and GATED are cppcheck's findings (template below) without and with the
      suppressions. Prints the remaining findings with their source line and one summary
      line; exit 1 if a finding remains, an entry covers no finding, or cppcheck's
      suppressions and this file's meaning disagree (a translation bug).

FILES lists the checked paths (relative to ROOT), one a line. Findings are read in the
template '{file}:{line}:{column}: {severity}: {id}: {message}'.
"""
import fnmatch
import re
import sys
from collections import Counter

# MISRA C:2012 (with Amendments 1 and 2) classifies these rules as mandatory: no deviation.
MANDATORY = {"9.1", "12.5", "13.6", "17.3", "17.4", "17.6", "19.1", "21.13", "21.17",
             "21.18", "21.19", "21.20", "22.2", "22.4", "22.5", "22.6", "22.7", "22.8",
             "22.9"}

FINDING = re.compile(r"^(?P<file>.*?):(?P<line>-?\d+):(?P<col>-?\d+): (?P<sev>\w+): "
                     r"(?P<id>[^:\s]+): (?P<msg>.*)$")
MISRA_ID = "misra-c2012-"


class Entry:
    def __init__(self, lineno, rule, category, locations):
        self.lineno = lineno
        self.rule = rule
        self.category = category
        self.locations = locations   # list of (glob, function or None)
        self.reason = []
        self.spans = []              # resolved: (glob, None) or (path, (first, last))
        self.used = 0


def fail(msg):
    print(f"misra-deviations: {msg}", file=sys.stderr)
    sys.exit(2)


def parse(path):
    entries = []
    with open(path, encoding="utf-8") as f:
        for n, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if not line.strip() or line.startswith("#"):
                continue
            if line[0] in " \t":
                if not entries:
                    fail(f"{path}:{n}: a reason line before any entry")
                entries[-1].reason.append(line.strip())
                continue
            words = line.split()
            if len(words) < 3:
                fail(f"{path}:{n}: want '<rule> <advisory|required> <location>...'")
            rule, category, locs = words[0], words[1], words[2:]
            if not re.fullmatch(r"\d+\.\d+", rule):
                fail(f"{path}:{n}: '{rule}' is not a MISRA C:2012 rule number")
            if rule in MANDATORY:
                fail(f"{path}:{n}: rule {rule} is mandatory: it cannot be deviated")
            if category not in ("advisory", "required"):
                fail(f"{path}:{n}: category '{category}' is not advisory or required")
            parsed = []
            for loc in locs:
                if "[" in loc or loc.startswith("/") or ".." in loc.split("/"):
                    fail(f"{path}:{n}: location '{loc}': a path from the root, * and ? only")
                glob, _, func = loc.partition(":")
                if func and not re.fullmatch(r"[A-Za-z_]\w*", func):
                    fail(f"{path}:{n}: location '{loc}': '{func}' is not a function name")
                if func and ("*" in glob or "?" in glob):
                    fail(f"{path}:{n}: location '{loc}': a function needs one file, no glob")
                parsed.append((glob, func or None))
            entries.append(Entry(n, rule, category, parsed))
    for e in entries:
        if len(" ".join(e.reason)) < 40:
            fail(f"{path}:{e.lineno}: rule {e.rule}: the reason is missing or too short")
    return entries


def function_span(root, path, func):
    """Lines (first, last) of the definition of func: its name line to the closing brace."""
    with open(f"{root}/{path}", encoding="utf-8") as f:
        lines = f.read().split("\n")
    name = re.compile(r"^[A-Za-z_].*\b" + re.escape(func) + r"\s*\(")
    for i, text in enumerate(lines):
        if not name.match(text):
            continue
        j = i
        while j < len(lines) and not lines[j].startswith("{"):
            if lines[j].rstrip().endswith(";"):
                break                      # a declaration, not the definition
            j += 1
        if j >= len(lines) or not lines[j].startswith("{"):
            continue
        for k in range(j + 1, len(lines)):
            if lines[k].startswith("}"):
                return i + 1, k + 1
    return None


def resolve(entries, root, files, devpath):
    for e in entries:
        for glob, func in e.locations:
            if func is None:
                if not any(fnmatch.fnmatchcase(f, glob) for f in files):
                    fail(f"{devpath}:{e.lineno}: '{glob}' matches no checked file")
                e.spans.append((glob, None))
            else:
                if glob not in files:
                    fail(f"{devpath}:{e.lineno}: '{glob}' is not a checked file")
                span = function_span(root, glob, func)
                if span is None:
                    fail(f"{devpath}:{e.lineno}: no definition of {func}() in {glob}")
                e.spans.append((glob, span))


def covers(entry, finding):
    if finding["id"] != MISRA_ID + entry.rule:
        return False
    for glob, span in entry.spans:
        if span is None:
            if fnmatch.fnmatchcase(finding["file"], glob):
                return True
        elif finding["file"] == glob and span[0] <= finding["line"] <= span[1]:
            return True
    return False


def suppressions(entries):
    out = []
    for e in entries:
        for glob, span in e.spans:
            if span is None:
                out.append(f"{MISRA_ID}{e.rule}:{glob}")
            else:
                out.extend(f"{MISRA_ID}{e.rule}:{glob}:{n}" for n in range(span[0], span[1] + 1))
    return out


def read_findings(path):
    found = []
    with open(path, encoding="utf-8", errors="replace") as f:
        for raw in f:
            line = raw.rstrip("\n")
            if not line.strip():
                continue
            m = FINDING.match(line)
            if m is None:   # anything cppcheck says that is not a finding is a failure too
                found.append({"file": "?", "line": 0, "col": 0, "sev": "error",
                              "id": "cppcheck-output", "msg": line})
                continue
            d = m.groupdict()
            d["line"], d["col"] = int(d["line"]), int(d["col"])
            found.append(d)
    return found


def rule_key(rule):
    """15.5 < 17.7 < misra-free ids (cppcheck's own checks sort last)."""
    parts = rule.split(".")
    if len(parts) == 2 and all(p.isdigit() for p in parts):
        return (0, int(parts[0]), int(parts[1]), "")
    return (1, 0, 0, rule)


def key(f):
    return (f["file"], f["line"], f["col"], f["id"])


def show(root, f):
    text = f["msg"]
    if f["id"].startswith(MISRA_ID):
        try:
            with open(f"{root}/{f['file']}", encoding="utf-8") as src:
                text = "| " + src.read().split("\n")[f["line"] - 1].strip()
        except (OSError, IndexError):
            pass
    return f"{f['file']}:{f['line']}:{f['col']}: {f['id']} {text}"


def main(argv):
    if len(argv) < 4 or argv[0] not in ("suppressions", "report"):
        print(__doc__, file=sys.stderr)
        return 2
    cmd, devpath, root, listpath = argv[:4]
    with open(listpath, encoding="utf-8") as f:
        files = [x.strip() for x in f if x.strip()]
    entries = parse(devpath)
    resolve(entries, root, files, devpath)
    if cmd == "suppressions":
        with open(argv[4], "w", encoding="utf-8") as out:
            out.write("\n".join(suppressions(entries)) + "\n")
        return 0

    raw, gated = read_findings(argv[4]), read_findings(argv[5])
    expected = []
    for f in raw:
        hit = [e for e in entries if covers(e, f)]
        for e in hit:
            e.used += 1
        if not hit:
            expected.append(f)
    status = 0
    for f in sorted(gated, key=key):
        print(show(root, f))
    if gated:
        status = 1
    if {key(f) for f in expected} != {key(f) for f in gated}:
        print("misra: cppcheck's suppressions and the deviations file disagree on:")
        for f in sorted({key(f) for f in expected} ^ {key(f) for f in gated}):
            print("  {}:{}:{}: {}".format(*f))
        status = 1
    for e in entries:
        if e.used == 0:
            print(f"{devpath}:{e.lineno}: the deviation of rule {e.rule} covers no finding: "
                  "remove it")
            status = 1
    n_c = sum(1 for f in files if f.endswith(".c"))
    per_rule = Counter()
    entries_per_rule = Counter()
    for e in entries:
        per_rule[e.rule] += e.used
        entries_per_rule[e.rule] += 1
    rules = sorted(per_rule, key=rule_key)
    detail = ", ".join(f"{r}: {per_rule[r]}" for r in rules)
    left = Counter(f["id"].replace(MISRA_ID, "") for f in gated)
    left_detail = ", ".join(f"{r}: {left[r]}" for r in sorted(left, key=rule_key))
    print(f"MISRA C:2012 (cppcheck + misra addon): {len(files)} files ({n_c} .c, "
          f"{len(files) - n_c} .h), {len(gated)} findings"
          + (f" ({left_detail})" if gated else "") + "; "
          f"{sum(e.used for e in entries)} findings deviated by "
          f"{sum(1 for e in entries if e.used)} of {len(entries)} deviations ({detail})")
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
