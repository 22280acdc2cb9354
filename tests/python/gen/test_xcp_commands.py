"""The XCP slave's command set (sat_tools.spec.xcp_commands, the [[xcp.command]] rows of
data/sat_params.toml): the rows against what docs/xcp.md documents (the Commands table's codes
and lengths, in its order; the Protection table's resources) and against the codes of
eps/eps_xcp.h; the generated command table (`sat-gen xcp-commands`, its staleness in
test_codegen.py) holding one row per command; a set the slave cannot dispatch refused."""
import copy
import pathlib
import re

import pytest

from sat_tools.gen import xcp_commands_c
from sat_tools.model import params
from sat_tools.spec import xcp_commands

ROOT = pathlib.Path(__file__).resolve().parents[3]
XCP_MD = ROOT / "docs" / "xcp.md"


def _md_section(title: str) -> str:
    text = XCP_MD.read_text(encoding="utf-8")
    return text.split(f"\n## {title}\n", 1)[1].split("\n## ", 1)[0]


def test_the_rows_are_the_commands_table_of_the_docs():
    rows = re.findall(r"^\| ([A-Z_]+) \| ([0-9A-F]{2}) \| (\d+)[^|]*\|", _md_section("Commands"), re.M)
    assert len(rows) >= 20
    documented = [(name, int(code, 16), int(length)) for name, code, length in rows]
    assert documented == [(c.name, c.code, c.length) for c in xcp_commands.commands()]


def test_the_resources_are_the_protection_table_of_the_docs():
    """Each row of the table lists its commands before a ';' or ':'; the CAL/PAG row then names
    the reads that need CAL/PAG by the region they read: commands of no resource, which the
    row of none leaves out."""
    cmds = xcp_commands.commands()
    names = {c.name for c in cmds}
    want = {"CAL/PAG": "CAL_PAG", "DAQ": "DAQ", "none": ""}
    got, reads = {}, set()
    for resource, text in re.findall(r"^\| (CAL/PAG|DAQ|none) \| ([^|]+)\|", _md_section("Protection"), re.M):
        listed, rest = (re.split(r"[;:]", text, maxsplit=1) + [""])[:2]
        got[want[resource]] = set(re.findall(r"\b[A-Z][A-Z_]+\b", listed)) & names
        if resource == "CAL/PAG":
            listed_reads = re.search(r"the reads ((?:[A-Z_]+(?:, | and )?)+)", rest).group(1)
            reads = set(re.findall(r"\b[A-Z][A-Z_]+\b", listed_reads)) & names
    assert reads == {"UPLOAD", "SHORT_UPLOAD", "BUILD_CHECKSUM"}
    assert got == {r: {c.name for c in cmds if c.resource == r} - (reads if r == "" else set())
                   for r in want.values()}
    assert {c.resource for c in cmds if c.name in reads} == {""}
    assert xcp_commands.RESOURCES == {"": 0, "CAL_PAG": 0x01, "DAQ": 0x04}  # eps/eps_xcp.h's bits


def test_the_codes_are_those_of_the_public_header():
    header = (ROOT / "firmware/include/eps/eps_xcp.h").read_text(encoding="utf-8")
    defines = re.findall(r"^#define EPS_XCP_CMD_(\w+) 0x([0-9A-F]+)u$", header, re.M)
    codes = {name: int(v, 16) for name, v in defines}
    assert codes == {c.name: c.code for c in xcp_commands.commands()}


def test_the_generated_table_has_one_row_per_command():
    text = (ROOT / xcp_commands_c.SOURCE_C).read_text(encoding="utf-8")
    rows = re.findall(r"^    \{EPS_XCP_CMD_(\w+), (\d)u, (0u|EPS_XCP_RESOURCE_\w+), (\w+)\},$", text, re.M)
    resource = {"0u": "", "EPS_XCP_RESOURCE_CAL_PAG": "CAL_PAG", "EPS_XCP_RESOURCE_DAQ": "DAQ"}
    assert [(n, int(k), resource[r], h) for n, k, r, h in rows] == [
        (c.name, c.length, c.resource, c.handler) for c in xcp_commands.commands()]
    header = (ROOT / xcp_commands_c.HEADER).read_text(encoding="utf-8")
    assert f"#define EPS_XCP_COMMAND_COUNT {len(rows)}u" in header
    for c in xcp_commands.commands():  # every handler declared for the files that define it
        assert re.search(rf"^uint8_t {c.handler}\(eps_xcp_t \*x,", header, re.M), c.handler


@pytest.mark.parametrize("change, says", [
    (lambda rows: rows.append(dict(rows[0], name="CONNECT_AGAIN")), "code is another row's"),
    (lambda rows: rows.append(dict(rows[0], code=0x01)), "name is another row's"),
    (lambda rows: rows[0].update(length=0), "length 0"),
    (lambda rows: rows[0].update(length=9), "length 9"),
    (lambda rows: rows[0].update(resource="PGM"), "unknown resource"),
    (lambda rows: rows[0].update(name="connect"), "not an upper-case C name"),
    (lambda rows: rows[0].update(code=0x100), "is not a byte"),
    (lambda rows: rows.clear(), "no \\[\\[xcp.command\\]\\] row"),
])
def test_a_command_set_the_slave_cannot_dispatch_is_refused(change, says):
    table = copy.deepcopy(params.TABLE)
    change(table["xcp"]["command"])
    with pytest.raises(ValueError, match=says):
        xcp_commands.commands(table)
