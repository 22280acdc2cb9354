"""The generated sources are what `sat-gen` generates now; a stale one is detected, a changed
source (DBC, parameter table, catalogue, bench CSV) makes `sat-gen --check` fail until
regenerated, and bad input is refused with one line and exit 2."""
import pathlib
import re
import shutil
import subprocess

import pytest

from sat_tools.gen import builtins_c, params_c, protocol_c, tables_c, xcp_commands_c
from sat_tools.gen import cli as gen_cli
from sat_tools.gen import repo as gen_repo

ROOT = pathlib.Path(__file__).resolve().parents[3]


def test_committed_files_are_fresh():
    assert gen_cli.main(["--check"]) == 0


def _tree(tmp_path: pathlib.Path, *rel: str) -> pathlib.Path:
    """A minimal checkout under tmp_path holding copies of the files rel."""
    for r in ("firmware/can/sat_ecu.dbc", *rel):
        (tmp_path / r).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / r, tmp_path / r)
    (tmp_path / "lib" / "src").mkdir(parents=True, exist_ok=True)
    return tmp_path


def _move_status_id(root: pathlib.Path, new_id: int) -> None:
    """SAT_STATUS (274 = 0x112) gets identifier new_id everywhere in the DBC."""
    dbc = root / "firmware" / "can" / "sat_ecu.dbc"
    text, n = re.subn(r"\b274\b", str(new_id), dbc.read_text())
    assert n >= 3
    dbc.write_text(text)


def test_moving_a_frame_id_breaks_the_check_until_regenerated(tmp_path, capsys):
    root = _tree(tmp_path, protocol_c.HEADER, protocol_c.SOURCE_C)
    assert gen_cli.main(["protocol", "--check", "--root", str(root)]) == 0
    _move_status_id(root, 0x113)
    assert gen_cli.main(["protocol", "--check", "--root", str(root)]) == 1
    assert "eps_protocol.h is stale" in capsys.readouterr().err
    assert gen_cli.main(["protocol", "--root", str(root)]) == 0  # regenerates
    assert gen_cli.main(["protocol", "--check", "--root", str(root)]) == 0
    # the build follows: the regenerated codec compiles (warnings as errors) with the new id
    main_c = tmp_path / "main.c"
    main_c.write_text('#include "eps/eps_protocol.h"\nint main(void) { return EPS_ID_STATUS == 0x113u '
                      "? 0 : 1; }\n")
    exe = tmp_path / "a.out"
    subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-Wconversion", "-Werror",
                    f"-I{root / 'firmware' / 'include'}", str(main_c),
                    str(root / protocol_c.SOURCE_C), "-o", str(exe)], check=True)
    assert subprocess.run([str(exe)]).returncode == 0


def test_the_dbc_param_ids_must_match_the_parameter_table(tmp_path, capsys):
    root = _tree(tmp_path, params_c.TYPES_H, params_c.RULES_H, params_c.PROTOCOL_MD)
    assert gen_cli.main(["params", "--check", "--root", str(root)]) == 0
    dbc = root / "firmware" / "can" / "sat_ecu.dbc"
    dbc.write_text(dbc.read_text().replace('VAL_ 289 param_id 1 "C_THETA"',
                                           'VAL_ 289 param_id 1 "C_THETA_X"'))
    assert gen_cli.main(["params", "--check", "--root", str(root)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "SAT_PARAM_ACK.param_id value table" in err


def test_a_hand_edit_of_the_docs_table_is_stale(tmp_path):
    root = _tree(tmp_path, params_c.TYPES_H, params_c.RULES_H, params_c.PROTOCOL_MD)
    md = root / params_c.PROTOCOL_MD
    md.write_text(md.read_text().replace("| 5 000..20 000 |", "| 5 000..20 001 |"))
    assert gen_cli.main(["params", "--check", "--root", str(root)]) == 1
    assert gen_cli.main(["params", "--root", str(root)]) == 0
    assert md.read_text() == (ROOT / params_c.PROTOCOL_MD).read_text()


def test_stale_builtins_are_detected(tmp_path):
    root = _tree(tmp_path, builtins_c.SOURCE_C)
    assert gen_cli.main(["builtins", "--check", "--root", str(root)]) == 0
    stale = root / builtins_c.SOURCE_C
    stale.write_text(stale.read_text().replace("267000", "267001"))
    assert gen_cli.main(["builtins", "--check", "--root", str(root)]) == 1


def test_a_stale_xcp_command_table_is_detected(tmp_path):
    root = _tree(tmp_path, xcp_commands_c.HEADER, xcp_commands_c.SOURCE_C)
    args = ["xcp-commands", "--check", "--root", str(root)]
    assert gen_cli.main(args) == 0
    table = root / xcp_commands_c.SOURCE_C
    good = table.read_text(encoding="utf-8")
    table.write_text(good.replace("{EPS_XCP_CMD_SET_MTA, 8u,", "{EPS_XCP_CMD_SET_MTA, 7u,"), encoding="utf-8")
    assert gen_cli.main(args) == 1
    assert gen_cli.main(["xcp-commands", "--root", str(root)]) == 0  # regenerates
    assert table.read_text(encoding="utf-8") == good


def test_stale_tables_are_detected(tmp_path, monkeypatch):
    root = _tree(tmp_path, gen_repo.TABLES_REL, gen_repo.EXAMPLE_REL)
    rendered = tables_c.render_tables()  # the slow part (proofs), once: the check logic is tested
    monkeypatch.setattr(tables_c, "render_tables", lambda: rendered)
    args = ["tables", "--check", "--root", str(root)]
    assert gen_cli.main(args) == 0
    # a changed table value, then a changed bench point: each makes the check fail
    tables_file = root / gen_repo.TABLES_REL
    good = tables_file.read_text()
    tables_file.write_text(good.replace("const sat_lut_t sat_lut_parabola_norm = {",
                                        "const sat_lut_t sat_lut_parabola_norm = { "))
    assert gen_cli.main(args) == 1
    tables_file.write_text(good)
    csv_copy = tmp_path / "measured_example.csv"
    lines = gen_repo.EXAMPLE_CSV.read_text().splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith("1.000,"))
    lines[i] = "1.000,175.0000"
    csv_copy.write_text("\n".join(lines) + "\n")
    monkeypatch.setattr(gen_repo, "example_csv", lambda: csv_copy)
    assert gen_cli.main(args) == 1
    assert gen_cli.main(["tables", "--root", str(root)]) == 0  # regenerates
    assert gen_cli.main(args) == 0


@pytest.mark.parametrize("argv, says", [
    (["synthetic-csv", "-o", "x.csv", "--tire", "7"], "--tire 7: the catalogue has slots 0..1"),
    (["synthetic-csv", "-o", "x.csv", "--step-deg", "0"], "--step-deg must be > 0"),
    (["synthetic-csv"], "required: -o/--output"),
    (["measured", "missing.csv", "--name", "t", "-o", "t.c"], "missing.csv"),
    (["measured", "x.csv", "--name", "not an identifier", "-o", "t.c"], "not a C identifier"),
    (["nonsense"], "invalid choice"),
    (["protocol", "--root", "/nonexistent"], "is not a checkout"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, monkeypatch, capsys, argv, says):
    monkeypatch.chdir(tmp_path)
    try:
        rc = gen_cli.main(argv)
    except SystemExit as exc:  # argparse's own refusals
        rc = exc.code
    err = capsys.readouterr().err
    assert rc == 2
    assert says in err and "Traceback" not in err
    assert err.strip().count("\n") == 0 or err.startswith("usage:")
    assert not (tmp_path / "x.csv").exists() and not (tmp_path / "t.c").exists()


def test_an_unreadable_dbc_is_exit_2(tmp_path, capsys):
    root = _tree(tmp_path, protocol_c.HEADER)
    (root / "firmware" / "can" / "sat_ecu.dbc").write_text("BO_ this is not a DBC\n")
    assert gen_cli.main(["protocol", "--check", "--root", str(root)]) == 2
    assert "sat_ecu.dbc" in capsys.readouterr().err


def test_the_generator_refuses_what_it_cannot_express(tmp_path):
    import cantools

    text = (ROOT / "firmware" / "can" / "sat_ecu.dbc").read_text()
    for old, new, says in [
        (" SG_ slip_fl : 16|16@1-", " SG_ slip_fl : 16|16@0-", "Intel"),
        (" SG_ slip_fl : 16|16@1- (0.001,0)", " SG_ slip_fl : 16|16@1- (0.01,0)", "no field suffix"),
        (" SG_ seq : 56|8@1+ (1,0) [0|255] \"\" SAT_ECU", " SG_ seq : 55|8@1+ (1,0) [0|255] \"\" SAT_ECU",
         "overlaps"),
        ("BO_ 274 SAT_STATUS: 8", "BO_ 274 SAT_STATUS: 7", "beyond the frame.s 7 bytes"),
    ]:
        assert old in text, old
        db = cantools.database.load_string(text.replace(old, new, 1), strict=False)
        with pytest.raises(ValueError, match=says):
            protocol_c.render_header(db)
    extended = re.sub(r"\b272\b", str(0x80000000 | 0x110), text)  # cantools' extended-id flag
    with pytest.raises(ValueError, match="extended identifiers"):
        protocol_c.render_header(cantools.database.load_string(extended, strict=False))
