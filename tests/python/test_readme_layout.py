"""The README's layout table matches the tree: every path it names exists, and every part of
the tree a reader looks for (top-level entries, the folders of tests/ and host_tools/, each
module of the host package) is named in it."""
import fnmatch
import pathlib
import re
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[2]


def layout_paths(readme: str) -> list[str]:
    """The paths of the first column of the README's "## Layout" table, expanded: `a/{b,c}.py`
    gives a/b.py and a/c.py, and "`a/b.py`, `c.py`" names c.py beside a/b.py."""
    section = readme.split("\n## Layout\n", 1)[1].split("\n## ", 1)[0]
    out = []
    for row in re.findall(r"^\| (.+?) \| .* \|$", section, re.M):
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


def test_every_named_path_exists():
    paths = layout_paths((ROOT / "README.md").read_text(encoding="utf-8"))
    assert len(paths) > 30
    files = tracked()
    missing = [p for p in paths
               if not any(fnmatch.fnmatch(f, p) or f.startswith(p.rstrip("/") + "/") for f in files)]
    assert missing == []


def _named(path: str, paths: list[str]) -> bool:
    return any(p.rstrip("/") == path or fnmatch.fnmatch(path, p) or path.startswith(p.rstrip("/") + "/")
               for p in paths)


def test_every_part_of_the_tree_is_named():
    paths = layout_paths((ROOT / "README.md").read_text(encoding="utf-8"))
    files = tracked()
    wanted = {f.split("/")[0] for f in files if f.split("/")[0] not in (".gitignore", "README.md")}
    wanted |= {"/".join(f.split("/")[:2]) for f in files
               if f.startswith(("tests/", "host_tools/")) and f.count("/") >= 2}
    wanted |= {f for f in files if re.fullmatch(r"host_tools/sat_tools/[a-z_0-9]+\.py", f)
               and not f.endswith("__init__.py")}
    # lib/ and firmware/ are described file by file in their own rows and firmware/README.md
    wanted = {w for w in wanted if not w.startswith(("lib/", "firmware/"))} | {"lib", "firmware"}
    unnamed = sorted(w for w in wanted if not _named(w, paths) and not any(
        p.startswith(w + "/") for p in paths))
    assert unnamed == []


def test_the_check_sees_a_missing_row():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    row = next(line for line in readme.splitlines()
               if line.startswith("| `host_tools/sat_tools/resources.py`"))
    paths = layout_paths(readme.replace(row + "\n", ""))
    assert not _named("host_tools/sat_tools/resources.py", paths)
    assert _named("host_tools/sat_tools/resources.py", layout_paths(readme))
