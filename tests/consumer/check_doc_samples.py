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
import sys
import tempfile

from tally import Tally, failure

FENCE_RE = re.compile(r"^```c\n(.*?)^```$", re.M | re.S)
FLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"]
MAIN = "int main(void);\nint main(void)\n{\n    return 0;\n}\n"


def samples(doc: pathlib.Path) -> list[tuple[int, str]]:
    """(line of the opening fence, the block's text) of every ```c block."""
    text = doc.read_text(encoding="utf-8")
    return [(text.count("\n", 0, m.start()) + 1, m.group(1)) for m in FENCE_RE.finditer(text)]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cc", required=True)
    ap.add_argument("-I", dest="include", action="append", default=[])
    ap.add_argument("--lib", action="append", default=[])
    ap.add_argument("docs", nargs="+", type=pathlib.Path)
    a = ap.parse_args()
    tally = Tally("check_doc_samples")
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        (work / "main.c").write_text(MAIN, encoding="utf-8")
        main_obj = work / "main.o"
        error = failure([a.cc, *FLAGS, "-c", work / "main.c", "-o", main_obj])
        if error:
            tally.fail(f"the empty main does not compile:\n{error}")
            return tally.status("samples")
        for doc in a.docs:
            found = samples(doc)
            if not found:
                tally.fail(f"{doc}: no ```c block")
            for line, code in found:
                src = work / f"sample{tally.total + 1}.c"
                src.write_text(code, encoding="utf-8")
                obj = src.with_suffix(".o")
                error = failure([a.cc, *FLAGS, *(f"-I{d}" for d in a.include), "-c", src,
                                 "-o", obj])
                if not error:
                    own_main = re.search(r"\bint\s+main\s*\(", code) is not None
                    error = failure([a.cc, obj, *([] if own_main else [main_obj]), *a.lib,
                                     "-o", src.with_suffix("")])
                tally.note(f"{doc}:{line}", error, "compiles and links", "the sample does not build")
    return tally.status("samples")

if __name__ == "__main__":
    sys.exit(main())
