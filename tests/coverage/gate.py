#!/usr/bin/python3
"""The coverage gate's own steps on gcovr's JSON files (called by tests/coverage/run).

  gate.py exclude REPORT OUT       REPORT with the lines of UNREACHABLE marked excluded (what
                                   a GCOVR_EXCL_LINE marker does), written to OUT; fails if
                                   an entry no longer matches its source or one of its lines ran
  gate.py threshold SUMMARY KIND MIN LABEL
                                   checks gcovr's --json-summary SUMMARY: KIND (line or branch)
                                   covered * 100 >= MIN * total, in integers; prints the figure
  gate.py uncover REPORT OUT ROOT  negative control: REPORT with the first executed line under
                                   ROOT made unexecuted
  gate.py run-unreachable REPORT OUT
                                   negative control: REPORT with the first UNREACHABLE line
                                   made executed

Paths are relative to the repository root (gcovr -r).
"""
import json
import sys

# Defensive code that no input reaches, not counted in the line coverage of lib/. One entry
# per block: the file, a text found on exactly one line of it (the block's first line), the
# number of lines of the block, and why no input reaches it. A GCOVR_EXCL_LINE marker would
# drop the line as well, but would not notice if the line ever ran: every entry here is checked
# on every run (its anchor must match one line, and none of its lines may have run).
UNREACHABLE = [
    {
        "file": "lib/src/sat_analytic.c",
        "anchor": "return st; /* unreachable after validation",
        "lines": 1,
        "reason": "sat_mtmax_eq12_mNm() fails only for C_theta, theta_A or K_t out of range, "
                  "and sat_params_validate() has just accepted all three (sat_model_init_begin)",
    },
    {
        "file": "lib/src/sat_tire.c",
        "anchor": "/* unreachable for a valid set; no half-made t */",
        "lines": 2,
        "reason": "for a set sat_analytic_init() accepted, sat_smiley_horne_init() returns "
                  "SAT_OK or SAT_ERR_NOT_AVAILABLE: the validation passes again, and every "
                  "ratio it passes to sat_lut_model_init() (x per mdeg 200 C_theta / "
                  "(a phi R_N), end 2.925, mN·m per y a phi R_N / 1e5) is inside the limits "
                  "of sat/sat_lut.h for every valid set",
    },
]


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def save(report, path):
    with open(path, "w", encoding="utf-8") as f:
        json.dump(report, f)


def counted(line):
    return not line["gcovr/noncode"] and not line["gcovr/excluded"]


def unreachable_lines():
    """(file, line number, reason) of every UNREACHABLE line, from the current sources."""
    out = []
    for e in UNREACHABLE:
        with open(e["file"], encoding="utf-8") as f:
            src = f.read().split("\n")
        hits = [i + 1 for i, text in enumerate(src) if e["anchor"] in text]
        if len(hits) != 1:
            raise SystemExit(f"gate: {e['file']}: the anchor {e['anchor']!r} of an unreachable "
                             f"block is on {len(hits)} lines, not 1: update UNREACHABLE")
        out += [(e["file"], hits[0] + k, e["reason"]) for k in range(e["lines"])]
    return out


def cmd_exclude(report_path, out_path):
    report = load(report_path)
    files = {f["file"]: f for f in report["files"]}
    errors = []
    for path, number, reason in unreachable_lines():
        lines = {ln["line_number"]: ln for ln in files.get(path, {"lines": []})["lines"]}
        line = lines.get(number)
        if line is None or not counted(line):
            errors.append(f"{path}:{number} is listed as unreachable but is no counted line")
        elif line["count"] != 0:
            errors.append(f"{path}:{number} is listed as unreachable but ran "
                          f"{line['count']} times")
        else:
            # what gcovr 5.2 itself does with a line under an exclusion marker
            line["gcovr/noncode"] = True
            line["gcovr/excluded"] = True
            line["branches"] = []
            print(f"not counted, unreachable: {path}:{number}: {reason}")
    if errors:
        raise SystemExit("gate: " + "\ngate: ".join(errors))
    save(report, out_path)


def cmd_threshold(summary_path, kind, minimum, label):
    s = load(summary_path)
    covered, total = s[f"{kind}_covered"], s[f"{kind}_total"]
    ok = total > 0 and covered * 100 >= int(minimum) * total
    pct = 100.0 * covered / total if total else 0.0
    print(f"{label:<24} {pct:6.2f} % ({covered} of {total})  threshold {minimum} %  "
          f"{'ok' if ok else 'FAIL'}")
    return 0 if ok else 1


def cmd_uncover(report_path, out_path, root):
    report = load(report_path)
    for f in report["files"]:
        if not f["file"].startswith(root):
            continue
        for line in f["lines"]:
            if counted(line) and line["count"] > 0:
                line["count"] = 0
                print(f"negative control: {f['file']}:{line['line_number']} made unexecuted")
                save(report, out_path)
                return
    raise SystemExit(f"gate: no executed line under {root}")


def cmd_run_unreachable(report_path, out_path):
    report = load(report_path)
    path, number, _ = unreachable_lines()[0]
    for f in report["files"]:
        if f["file"] == path:
            for line in f["lines"]:
                if line["line_number"] == number:
                    line["count"] = 1
                    print(f"negative control: {path}:{number} made executed")
                    save(report, out_path)
                    return
    raise SystemExit(f"gate: {path}:{number} is not in the report")


def main(argv):
    cmds = {"exclude": (cmd_exclude, 2), "threshold": (cmd_threshold, 4),
            "uncover": (cmd_uncover, 3), "run-unreachable": (cmd_run_unreachable, 2)}
    if len(argv) < 2 or argv[1] not in cmds or len(argv) - 2 != cmds[argv[1]][1]:
        raise SystemExit(__doc__)
    fn, _ = cmds[argv[1]]
    return fn(*argv[2:]) or 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
