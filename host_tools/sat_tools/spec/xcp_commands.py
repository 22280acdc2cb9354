"""The command set of the firmware's XCP-on-CAN slave, from the [[xcp.command]] rows of
data/sat_params.toml: one source for the slave's generated command table (`sat-gen
xcp-commands`: firmware/src/generated/eps_xcp_commands.h and .c), through which the slave dispatches and from
which the fuzz target's model takes its lengths and resources, and for the checks of
docs/xcp.md's Commands and Protection tables and of the codes of eps/eps_xcp.h.

    commands()       the commands, in the order of the rows (Command)
    Command.handler  the C name of its handler
    RESOURCES        the resources a command can need, by the name a row gives
"""
from __future__ import annotations

import dataclasses
import re

from ..model.params import TABLE

SOURCE = "host_tools/sat_tools/data/sat_params.toml"
MAX_CTO = 8  # the longest command frame: one classic CAN frame (eps/eps_xcp.h: EPS_XCP_MAX_CTO)

# a row's resource: its protection bit (CONNECT's RESOURCE byte, GET_STATUS's byte 2); "" none
RESOURCES = {"": 0x00, "CAL_PAG": 0x01, "DAQ": 0x04}


@dataclasses.dataclass(frozen=True)
class Command:
    name: str  # the standard's, as in EPS_XCP_CMD_<name>
    code: int  # byte 0 of the command frame
    length: int  # the shortest frame, bytes
    resource: str  # a key of RESOURCES

    @property
    def handler(self) -> str:
        return f"eps_xcp_cmd_{self.name.lower()}"

    @property
    def resource_bit(self) -> int:
        return RESOURCES[self.resource]


def commands(table: dict | None = None) -> tuple[Command, ...]:
    """The rows of table (default: data/sat_params.toml); ValueError for a set the slave cannot
    dispatch (a name that is no C identifier, a code or name twice, a length outside
    1..MAX_CTO, an unknown resource)."""
    table = TABLE if table is None else table
    rows = table["xcp"].get("command", [])
    out = tuple(Command(r["name"], r["code"], r["length"], r["resource"]) for r in rows)
    if not out:
        raise ValueError(f"{SOURCE}: no [[xcp.command]] row")
    for c in out:
        if not re.fullmatch(r"[A-Z][A-Z0-9_]*", c.name):
            raise ValueError(f"{SOURCE}: command {c.name!r}: not an upper-case C name")
        if not 0 <= c.code <= 0xFF:
            raise ValueError(f"{SOURCE}: command {c.name}: code {c.code:#x} is not a byte")
        if not 1 <= c.length <= MAX_CTO:
            raise ValueError(f"{SOURCE}: command {c.name}: length {c.length} outside 1..{MAX_CTO}")
        if c.resource not in RESOURCES:
            raise ValueError(f"{SOURCE}: command {c.name}: unknown resource {c.resource!r} "
                             f"(one of {sorted(RESOURCES)})")
    for what, key in (("name", lambda c: c.name), ("code", lambda c: c.code)):
        seen: set = set()
        for c in out:
            if key(c) in seen:
                raise ValueError(f"{SOURCE}: command {c.name}: its {what} is another row's")
            seen.add(key(c))
    return out
