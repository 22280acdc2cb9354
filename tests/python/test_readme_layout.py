"""The README is the front door: its layout table names the wings of the tree (folders, not
modules) and every path it names exists; every top-level entry, every subpackage of
host_tools/sat_tools and every folder of tests/ is named in it; every document of docs/ is
linked from it; and it stays short (at most 200 lines)."""
import fnmatch
import pathlib
import re
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]
MAX_LINES = 200


def layout_paths(readme: str) -> list[str]:
    """The paths of the first column of the README's "## Layout" table, expanded: `a/{b,c}.py`
    gives a/b.py and a/c.py, and "`a/b.py`, `c.py`" names c.py beside a/b.py."""
    section = readme.split("\n## Layout\n", 1)[1].split("\n## ", 1)[0]
    out = []
    for row in re.findall(r"^\| (.+?) \| .* \|$", section, re.M):
        if row.strip() == "path":
            continue
        base = None
        for item in re.findall(r"`([^`]+)`", row):
            if "/" not in item and base is not None and "." in item:
                item = f"{base}/{item}"
            base = item.rsplit("/", 1)[0] if "/" in item else base
            m = re.search(r"\{([^}]+)\}", item)
            variants = [item[:m.start()] + v + item[m.end():] for v in m.group(1).split(",")] if m else [item]
            out.extend(variants)
    return out


def tracked() -> list[str]:
    names = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, check=True,
                           capture_output=True, text=True).stdout.split()
    return [f for f in names if (ROOT / f).exists()]  # not the deleted ones of the index


def _named(path: str, paths: list[str]) -> bool:
    """Named by its own path, a glob, or a path inside it (`tests/run` names tests)."""
    return any(p.rstrip("/") == path or fnmatch.fnmatch(path, p) or p.startswith(path + "/")
               for p in paths)


def wanted(files: list[str]) -> set[str]:
    """What the layout table must name: every top-level entry, every subpackage (a folder with an
    __init__.py) of host_tools/sat_tools, every folder and script of tests/."""
    out = {f.split("/")[0] for f in files if f.split("/")[0] not in (".gitignore", "README.md")}
    out |= {"/".join(f.split("/")[:3]) for f in files
            if re.fullmatch(r"host_tools/sat_tools/[a-z_0-9]+/__init__\.py", f)}
    out |= {"/".join(f.split("/")[:2]) for f in files if f.startswith("tests/")}
    return out


def unnamed(readme: str, files: list[str]) -> list[str]:
    paths = layout_paths(readme)
    return sorted(w for w in wanted(files) if not _named(w, paths))


def missing_paths(readme: str, files: list[str]) -> list[str]:
    return [p for p in layout_paths(readme)
            if not any(fnmatch.fnmatch(f, p) or f.startswith(p.rstrip("/") + "/") for f in files)]


def unlinked_docs(readme: str) -> list[str]:
    links = set(re.findall(r"\]\(([^)#\s]+)(?:#[^)\s]*)?\)", readme))
    return sorted(f"docs/{p.name}" for p in (ROOT / "docs").glob("*.md") if f"docs/{p.name}" not in links)


def _readme() -> str:
    return (ROOT / "README.md").read_text(encoding="utf-8")


def test_every_named_path_exists():
    readme = _readme()
    assert len(layout_paths(readme)) > 20
    assert missing_paths(readme, tracked()) == []


def test_every_wing_is_named():
    files = tracked()
    w = wanted(files)
    for wing in ("lib", "firmware", "host_tools", "tests", "docs", "host_tools/sat_tools/model",
                 "host_tools/sat_tools/verify", "tests/python", "tests/hil"):
        assert wing in w
    assert unnamed(_readme(), files) == []


def test_every_document_is_linked():
    assert len(list((ROOT / "docs").glob("*.md"))) >= 6
    assert unlinked_docs(_readme()) == []


def test_the_readme_is_short():
    assert len(_readme().splitlines()) <= MAX_LINES


def test_the_checks_see_what_is_missing():
    readme, files = _readme(), tracked()
    # a wing's row removed: reported
    row = next(line for line in readme.splitlines() if line.startswith("| `host_tools/sat_tools/fit/`"))
    assert unnamed(readme.replace(row + "\n", ""), files) == ["host_tools/sat_tools/fit"]
    # a new wing on disk that the README does not name: reported
    assert unnamed(readme, files + ["tests/newwing/run"]) == ["tests/newwing"]
    # a row naming a path that does not exist: reported
    ghost = readme.replace("| `tests/fuzz/` |", "| `tests/fuzz/`, `tests/nosuch/` |")
    assert missing_paths(ghost, files) == ["tests/nosuch/"]
    # a document no longer linked: reported
    assert unlinked_docs(readme.replace("](docs/xcp.md)", "](xcp)")) == ["docs/xcp.md"]
