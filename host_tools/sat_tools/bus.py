"""The CAN bus of the tools that open one (sat-host, sat-ecu-sim): python-can's own bus options
on a command line (add_bus_options: as can.logger and can.viewer take them, plus --context),
resolved as can.Bus resolves them (bus_config: the values given, then python-can's CAN_*
environment and config file, else socketcan on vcan0), opened (open_configured_bus) and named
in one line (describe_bus). Every failure is a BusError with a one-line message.
"""
from __future__ import annotations

import argparse
import configparser

import can
import can.cli

# the bus options of python-can's own tools (can.cli), their dest names: the keywords of can.Bus
BUS_OPTIONS = ("interface", "channel", "bitrate", "fd", "data_bitrate", "timing")


class BusError(Exception):
    """A bus that cannot be configured or opened: one line, exit 2."""


def add_bus_options(parser: argparse.ArgumentParser, title: str) -> None:
    """python-can's bus options (-i/--interface, -c/--channel, -b/--bitrate, --fd,
    --data-bitrate, --timing, --bus-kwargs KEY=VALUE ...) and --context SECTION."""
    can.cli.add_bus_arguments(parser, group_title=title)
    parser.add_argument("--context", metavar="SECTION",
                        help="the section of python-can's config file to read (default: [default])")


def bus_options(args: argparse.Namespace) -> dict:
    """The bus options given on the command line as keywords of bus_config (--bus-kwargs
    merged in, the named options winning)."""
    out = dict(getattr(args, "bus_kwargs", None) or {})
    out.update({k: getattr(args, k) for k in BUS_OPTIONS if getattr(args, k, None) is not None})
    for k in ("bitrate", "data_bitrate"):
        if k in out and not (isinstance(out[k], int) and out[k] > 0):
            raise BusError(f"--{k.replace('_', '-')} must be a positive number of bit/s, got {out[k]}")
    if getattr(args, "context", None) is not None:
        out["context"] = args.context
    return out


def bus_config(interface: str | None = None, channel=None, *, context: str | None = None,
               **kwargs) -> dict:
    """The configuration of the bus to open, resolved as can.Bus resolves it: the values
    given (interface, channel, bitrate, fd, ... and any keyword for the bus class), then
    python-can's CAN_* environment and config file (section `context`, else [default]);
    with no interface anywhere socketcan, and on socketcan without a channel vcan0.
    Raises BusError with a clear message, also for a context that neither the config files
    nor the environment define."""
    given = {k: v for k, v in dict(kwargs, interface=interface, channel=channel).items()
             if v is not None}
    if context is not None:
        try:
            defined = can.util.load_file_config(section=context) or can.util.load_environment_config(context)
        except (ValueError, OSError, configparser.Error) as exc:  # a broken file, CAN_CONFIG_* not JSON
            raise BusError(f"bad CAN bus configuration: {exc}") from None
        if not defined:
            raise BusError(f"no section [{context}] in python-can's config files "
                           f"({', '.join(can.util.CONFIG_FILES)}) and no CAN_*_{context} "
                           "environment variables")
    try:
        try:
            config = dict(can.util.load_config(config=given, context=context))
        except can.CanInterfaceNotImplementedError as exc:
            if '"None"' not in str(exc):  # an interface was named, and it does not exist
                raise
            config = dict(can.util.load_config(config={**given, "interface": "socketcan"},
                                               context=context))
    except (can.CanInterfaceNotImplementedError, ValueError, TypeError, KeyError) as exc:
        raise BusError(f"bad CAN bus configuration: {exc}") from None
    config.pop("context", None)
    if config["interface"] == "socketcan" and config.get("channel") is None:
        config["channel"] = "vcan0"
    return config


def describe_bus(config: dict) -> str:
    """interface, channel, and the bit rates if set: the line the tools print."""
    out = f"interface {config['interface']}, channel {config.get('channel')}"
    if config.get("bitrate"):
        out += f", bitrate {config['bitrate']}"
    if config.get("fd"):
        out += ", CAN FD" + (f", data bitrate {config['data_bitrate']}"
                             if config.get("data_bitrate") else "")
    if config.get("timing") is not None:
        out += f", timing {config['timing']}"
    return out


def open_configured_bus(config: dict) -> can.BusABC:
    """A python-can bus from a bus_config() dict. Raises BusError with a clear message."""
    interface, channel = config["interface"], config.get("channel")
    try:
        return can.Bus(**{**config, "receive_own_messages": False}, ignore_config=True)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        if exc.errno in (97,):  # EAFNOSUPPORT: the kernel has no CAN
            reason = "this kernel has no SocketCAN support (address family not supported)"
        raise BusError(f"cannot open CAN interface {channel!r} ({interface}): {reason}") from None
    except (can.CanError, can.CanInterfaceNotImplementedError, ImportError, ValueError,
            TypeError) as exc:
        cause = exc.__cause__
        detail = f"{exc}: {cause.strerror or cause}" if isinstance(cause, OSError) else f"{exc}"
        raise BusError(f"cannot open CAN interface {channel!r} ({interface}): {detail}") from None


def open_bus(interface: str | None, channel=None, *, context: str | None = None,
             **kwargs) -> can.BusABC:
    """A python-can bus: the values given, else python-can's config file and CAN_*
    environment variables, else socketcan on vcan0 (bus_config). Raises BusError."""
    return open_configured_bus(bus_config(interface, channel, context=context, **kwargs))
