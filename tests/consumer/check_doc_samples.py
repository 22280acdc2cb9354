#!/usr/bin/env python3
"""check_doc_samples.py --cc CC [-I DIR]... [--lib ARCHIVE]... DOC...: the C samples of the
documents compile and link as a user would build them.

Every fenced block of a DOC whose fence is ```c is a whole translation unit (the documents
write them so: the includes first, then declarations and functions). Each is compiled alone
with CC -std=c99 -Wall -Wextra -Werror -pedantic and the include directories, then linked with
an empty main() (unless it has its own) against the ARCHIVEs, so that every library function
it calls must exist. A DOC without a C block fails: the check would see nothing.
Exit 0 when every sample passes; otherwise each failure is printed with its document and line.
"""
import argparse
import pathlib
import re
import subprocess
import sys
import tempfile

FENCE_RE = re.compile(r"^```c\n(.*?)^```$", re.M | re.S)
FLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"]
MAIN = "int main(void);\nint main(void)\n{\n    return 0;\n}\n"


def samples(doc: pathlib.Path) -> list[tuple[int, str]]:
    """(line of the opening fence, the block's text) of every ```c block."""
    text = doc.read_text(encoding="utf-8")
    return [(text.count("\n", 0, m.start()) + 1, m.group(1)) for m in FENCE_RE.finditer(text)]


def run(cmd: list[str]) -> str:
    """"" on success, else the command and its output."""
    r = subprocess.run(cmd, capture_output=True, text=True)
    return "" if r.returncode == 0 else " ".join(cmd) + "\n" + r.stdout + r.stderr


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cc", required=True)
    ap.add_argument("-I", dest="include", action="append", default=[])
    ap.add_argument("--lib", action="append", default=[])
    ap.add_argument("docs", nargs="+", type=pathlib.Path)
    a = ap.parse_args()
    failures = total = 0
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        (work / "main.c").write_text(MAIN, encoding="utf-8")
        main_obj = work / "main.o"
        error = run([a.cc, *FLAGS, "-c", str(work / "main.c"), "-o", str(main_obj)])
        if error:
            print(f"check_doc_samples: the empty main does not compile:\n{error}")
            return 1
        for doc in a.docs:
            found = samples(doc)
            if not found:
                failures += 1
                print(f"check_doc_samples: {doc}: no ```c block")
            for line, code in found:
                total += 1
                where = f"{doc}:{line}"
                src = work / f"sample{total}.c"
                src.write_text(code, encoding="utf-8")
                obj = src.with_suffix(".o")
                error = run([a.cc, *FLAGS, *(f"-I{d}" for d in a.include), "-c", str(src),
                             "-o", str(obj)])
                if not error:
                    own_main = re.search(r"\bint\s+main\s*\(", code) is not None
                    objects = [str(obj)] + ([] if own_main else [str(main_obj)])
                    error = run([a.cc, *objects, *a.lib, "-o", str(src.with_suffix(""))])
                if error:
                    failures += 1
                    print(f"check_doc_samples: {where}: the sample does not build:\n{error}")
                else:
                    print(f"check_doc_samples: {where}: compiles and links")
    print(f"check_doc_samples: {total} samples, {failures} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
