"""The values of sat-host's options: argparse types, and the readers of the files the options
name (data files by name, tire files and catalogue names, bench CSVs, output folders), each
error one line (EcuError) before a bus is opened."""
from __future__ import annotations

import argparse
import contextlib
import math
import pathlib

from .. import resources
from ..command_line import InputError, input_file
from ..command_line import output_file as _output_file
from ..command_line import output_folder as _output_folder
from ..model.params import PARAMS, load_tire
from .ecu import EcuError, signal_range
from .sweep import engine as sweep_engine
from .sweep import report as sweep_report
from .sweep import rule as sweep_rule


def data_path(text: str) -> pathlib.Path:
    """A file given on the command line, or a packaged data file by its name
    (command_line.input_file)."""
    return input_file(text)


def tire_path(text: str) -> pathlib.Path:
    """--tire: a TOML file, or the name of a catalogue tire (vi3, rhs: the package's copy)."""
    path = pathlib.Path(text)
    if path.is_file():
        return path
    if path.is_dir():
        raise EcuError(f"--tire {text}: is a folder, not a TOML file")
    try:
        return resources.catalogue_file(text)
    except FileNotFoundError as exc:
        raise EcuError(f"--tire {text}: no such file, and {exc}") from None


def measured_reference(args) -> sweep_rule.MeasuredReference | None:
    """Model 3's reference (--measured-csv): the bench CSV, linear between points, odd,
    clamped, with the table's bound E3 (--measured-e3-mNm, default: what `sat-gen measured`
    is held to by default)."""
    path, e3_mNm = args.measured_csv, args.measured_e3_mNm
    if path is None:
        if e3_mNm is not None:
            raise EcuError("--measured-e3-mNm needs --measured-csv")
        if args.measured_set:
            raise EcuError("--measured-set needs --measured-csv (model 3's reference on those sets)")
        return None
    m = bench(path, "--measured-csv")
    try:
        return sweep_rule.measured_reference(m, e3_mNm)
    except ValueError as exc:  # E3
        raise EcuError(str(exc)) from None


@contextlib.contextmanager
def reading_bench_csv(label: str):
    """Turns the errors of reading a bench CSV into one-line EcuErrors, the file's own named
    by label (its option and path)."""
    from ..model.bench_csv import CsvError
    try:
        yield
    except InputError as exc:  # unreadable: its message names the file
        raise EcuError(f"{label.rsplit(' ', 1)[0]} {exc}" if " " in label else str(exc)) from None
    except OSError as exc:
        raise EcuError(f"{label}: {exc.strerror or exc}") from None
    except CsvError as exc:
        raise EcuError(exc.one_line()) from None


def bench(path: str, option: str = "--bench-csv"):
    """The points of a bench CSV given by option (bench_csv.read_measured_csv's rules; any
    torque at slip 0); EcuError (one line) otherwise."""
    from ..model.bench_csv import read_measured_csv
    with reading_bench_csv(f"{option} {path}"):
        return read_measured_csv(data_path(path), zero_tol_Nm=float("inf"))


def output_folder(path: pathlib.Path, what: str) -> pathlib.Path:
    """An output folder (sweep --out), made now with its parents (command_line.output_folder);
    `what` is the option. EcuError (one line) when it cannot be made."""
    try:
        return _output_folder(path, what)
    except InputError as exc:
        raise EcuError(str(exc)) from None


def output_file(path: str | pathlib.Path, what: str) -> pathlib.Path:
    """An output file (-o, --csv, --out-csv, --log): its folder must exist, it is never made
    (command_line.output_file); `what` is the option. EcuError (one line) otherwise."""
    try:
        return _output_file(path, what)
    except InputError as exc:
        raise EcuError(str(exc)) from None


def write_csv(res: sweep_engine.SweepResult, path: pathlib.Path) -> None:
    try:
        sweep_report.write_csv(res, path)
    except OSError as exc:
        raise EcuError(f"cannot write {path}: {exc.strerror or exc}") from None


def parse_assignments(items: list[str]) -> dict[int, int]:
    """name=value in SI units (the catalogue's keys, e.g. theta_a_deg=5) or raw=param_id:value.
    A value must fit SAT_PARAM_WRITE (param_id and value as the DBC gives them); whether it
    is in the parameter's range is the ECU's to say (its ack)."""
    by_key = {s.toml_key: s for s in PARAMS}
    id_lo, id_hi = signal_range("SAT_PARAM_WRITE", "param_id")
    v_lo, v_hi = signal_range("SAT_PARAM_WRITE", "value")
    out = {}
    for item in items:
        key, _, value = item.partition("=")
        try:
            if key in by_key:
                spec = by_key[key]
                pid, raw = spec.param_id, round(float(value) / spec.si_per_lsb)
            elif key == "raw":
                text_id, _, text_value = value.partition(":")
                pid, raw = int(text_id), int(text_value)
            else:
                raise EcuError(f"unknown parameter {key!r}; one of {', '.join(by_key)} or raw=ID:VALUE")
        except (ValueError, OverflowError):
            raise EcuError(f"--param {item}: not a number") from None
        if not id_lo <= pid <= id_hi:
            raise EcuError(f"--param {item}: param_id must be {id_lo}..{id_hi}")
        if not v_lo <= raw <= v_hi:
            raise EcuError(f"--param {item}: {raw} (protocol units) does not fit SAT_PARAM_WRITE's "
                           f"value, {v_lo}..{v_hi}")
        out[pid] = raw
    return out


def tire_values(text: str) -> dict[int, int]:
    """--tire: every parameter of a tire file or catalogue name, by param_id."""
    try:
        tire = load_tire(tire_path(text))
    except InputError as exc:  # unreadable: the message names the file
        raise EcuError(f"--tire {exc}") from None
    except (OSError, ValueError, TypeError) as exc:  # unreadable, bad TOML or values (tomllib's too)
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        raise EcuError(f"--tire {text}: {reason}") from None
    return {s.param_id: getattr(tire.params, s.field) for s in PARAMS}


def seconds(what: str, zero_ok: bool):
    """argparse type: a finite number of seconds, > 0 (or >= 0 when zero_ok)."""
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{what}: not a number: {text!r}") from None
        if not math.isfinite(v) or v < 0 or (v == 0 and not zero_ok):
            raise argparse.ArgumentTypeError(
                f"{what} must be a finite number of seconds {'>=' if zero_ok else '>'} 0, got {text}")
        return v
    return parse


def can_id(text: str) -> int:
    try:
        v = int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a CAN identifier: {text!r}") from None
    if not 0 <= v <= 0x7FF:
        raise argparse.ArgumentTypeError(f"{text}: an 11-bit identifier is 0..0x7FF")
    return v


def int_in(lo: int, hi: int, what: str):
    """argparse type: an integer in lo..hi (the width of its protocol field)."""
    def parse(text: str) -> int:
        try:
            v = int(text, 0)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{what}: not an integer: {text!r}") from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{what} must be {lo}..{hi}, got {v}")
        return v
    return parse
