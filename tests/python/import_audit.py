"""Imports every module of a copy of the package with an audit hook on `open` and prints, one
per line, each file of the package's checkout opened meanwhile and the package module whose
code opened it (the nearest frame of the package): `path<TAB>module file`. Files of Python
itself (.py, .pyc, extension modules) and the metadata of distributions (which python-can scans
for its plugins when imported) are not counted.
Run as: python import_audit.py PACKAGE_DIR (test_layers.py)."""
import importlib
import os
import pathlib
import pkgutil
import sys
import sysconfig

PKG = pathlib.Path(sys.argv[1]).resolve()
ROOT = PKG.parents[1]
SITE = [pathlib.Path(p).resolve() for p in {sys.prefix, sysconfig.get_paths()["purelib"]}]
seen = set()


def _package_frame():
    f = sys._getframe(2)
    while f is not None:
        name = pathlib.Path(f.f_code.co_filename)
        if name.is_absolute() and name.resolve().is_relative_to(PKG):
            return name.resolve().relative_to(PKG).as_posix()
        f = f.f_back
    return None


def hook(event, args):
    if event != "open" or not isinstance(args[0], str | bytes | os.PathLike):
        return
    path = os.fsdecode(args[0])
    if path.endswith((".py", ".pyc", ".so", ".pth")) or any(
            part in path for part in ("__pycache__", ".dist-info", ".egg-info", "__editable__")):
        return  # Python's own files, and the metadata of distributions that a library scans
    real = pathlib.Path(path).resolve()
    if not real.is_relative_to(ROOT) or real.is_dir() or any(real.is_relative_to(s) for s in SITE):
        return
    seen.add((real.relative_to(ROOT).as_posix(), _package_frame()))


sys.path.insert(0, str(PKG.parent))
sys.addaudithook(hook)
importlib.import_module(PKG.name)
for info in pkgutil.walk_packages([str(PKG)], PKG.name + "."):
    importlib.import_module(info.name)
for path, module in sorted(seen):
    print(f"{path}\t{module}")
