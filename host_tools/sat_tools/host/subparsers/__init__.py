"""sat-host's subcommands, one module each (as cantools' subparsers): `add_subparser(subparsers)`
adds its parser, `prepare(args)` reads and checks every input before a bus is opened, `run`
does the work and returns the exit status; OPENS says what run takes: "ecu" (an Ecu on the
bus), "bus" (the bus itself) or None (no bus)."""
from . import check, config, monitor, sweep, xcp

SUBCOMMANDS = {m.__name__: m for m in (sweep, config, check, xcp, monitor)}

__all__ = ["SUBCOMMANDS"]
