"""The generated C sources are what `sat-gen` generates now; a stale one is detected."""
import shutil

from sat_tools import codegen


def test_committed_files_are_fresh():
    assert codegen.main(["--check"]) == 0


def test_stale_file_is_detected(tmp_path, monkeypatch):
    stale = tmp_path / "lib" / "src" / "generated" / "sat_builtin_params.c"
    stale.parent.mkdir(parents=True)
    shutil.copy(codegen.BUILTINS_C, stale)
    monkeypatch.setattr(codegen, "REPO_ROOT", tmp_path)
    monkeypatch.setattr(codegen, "BUILTINS_C", stale)
    assert codegen.main(["--check"]) == 0
    stale.write_text(stale.read_text().replace("267000", "267001"))
    assert codegen.main(["--check"]) == 1
