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


def test_stale_tables_are_detected(tmp_path, monkeypatch):
    gen = tmp_path / "lib" / "src" / "generated"
    data = tmp_path / "host_tools" / "sat_tools" / "data"
    gen.mkdir(parents=True)
    data.mkdir(parents=True)
    paths = {}
    for attr, folder in (("TABLES_C", gen), ("EXAMPLE_C", gen), ("EXAMPLE_CSV", data)):
        src = getattr(codegen, attr)
        paths[attr] = folder / src.name
        shutil.copy(src, paths[attr])
        monkeypatch.setattr(codegen, attr, paths[attr])
    monkeypatch.setattr(codegen, "REPO_ROOT", tmp_path)
    rendered = codegen.render_tables()  # the slow part (proofs), once: the check logic is tested
    monkeypatch.setattr(codegen, "render_tables", lambda: rendered)
    assert codegen.main(["tables", "--check"]) == 0
    # a changed table value, then a changed bench point: each makes the check fail
    good = paths["TABLES_C"].read_text()
    paths["TABLES_C"].write_text(good.replace("const sat_lut_t sat_lut_parabola_norm = {",
                                              "const sat_lut_t sat_lut_parabola_norm = { "))
    assert codegen.main(["tables", "--check"]) == 1
    paths["TABLES_C"].write_text(good)
    csv = paths["EXAMPLE_CSV"].read_text().splitlines()
    i = next(k for k, line in enumerate(csv) if line.startswith("1.000,"))
    csv[i] = "1.000,175.0000"
    paths["EXAMPLE_CSV"].write_text("\n".join(csv) + "\n")
    assert codegen.main(["tables", "--check"]) == 1
    assert codegen.main(["tables"]) == 0  # regenerates
    assert codegen.main(["tables", "--check"]) == 0
