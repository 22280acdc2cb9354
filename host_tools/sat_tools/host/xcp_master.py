"""The XCP-on-CAN master of `sat-host xcp`, on pyxcp (the extra [xcp]): a session with the
ECU's XCP slave (docs/xcp.md) that reads and writes by name.

    with XcpSession(bus, symbols_from_layout(), secret=b"...") as x:  # or symbols_from_a2l(...)
        x.read_param(0, "theta_a_deg")                      # 5.0 (SI, the catalogue's unit)
        x.stage_param(6, "theta_a_deg", 4.5)                # a DOWNLOAD into page 0 of slot 6
        x.commit(6)                                         # set6.command = 1; XcpRefused if refused
        x.read_set(6)                                       # TireParams of the active set
        x.daq(["state", "ticks"], seconds=0.5)              # DAQ rows of event channel 0 (10 ms)
        x.read_curve(load_a2l("eps-sim.a2l")[1]["sat_lut_parabola_norm"])  # a table, raw
        x.load_table(6, table)                              # a measured table as set 6's model 3
        x.unload_table(6)                                   # set 6's own table again

Names (the A2L's, from the same map: sat_tools.spec.xcp_map): `set<S>.<key>` the staged value of
parameter <key> (a catalogue TOML key: theta_a_deg, k_t, ...) of slot S (page 0; page 1 is the
built-in sets, read only), `active<S>.<key>` the active set (read only), `set<S>.command`,
`set<S>.result`, `set<S>.flags` the slot's control bytes, every field of the measurement
area by its name (`state`, `steer_fl_mNm`, `max_exec_us`, ...), and `table_load.<field>` the
table load area (header fields, arrays x, y, slope, bucket). symbols_from_a2l() takes the
addresses from an A2L instead (pya2ldb), as a calibration tool does.

Protection (docs/xcp.md, "Protection"): the slave locks CAL/PAG and DAQ after CONNECT; with a
secret (`sat-host xcp --xcp-secret FILE`, read_secret()) the session unlocks both by GET_SEED and
UNLOCK, the key being the first 16 bytes of HMAC-SHA-256(secret, resource byte || seed), as
eps-sim computes it (key_of()). pyxcp takes the function as its seed_n_key_function.

Errors: XcpRefused (the slave's negative response: its code and name, e.g. ERR_WRITE_PROTECTED;
a refused commit also carries the slot's result byte), NoAnswer (no response within the
timeout), EcuError (bad names or values, pyxcp or pya2ldb missing: one line).
"""
from __future__ import annotations

import dataclasses
import logging
import pathlib
import struct
import threading
import time

from ..model.params import PARAMS, TireParams
from ..spec import xcp_key, xcp_map
from .ecu import EcuError, NoAnswer

XCP_EXTRA = "pip install 'sat-tools[xcp]'"
SLOTS = xcp_map.SLOTS
SPEC = {p.toml_key: p for p in PARAMS}
# the slot's result byte: SAT_PARAM_ACK's results (docs/xcp.md)
RESULTS = {0: "OK", 2: "value out of range", 3: "set inconsistent", 6: "locked"}
# ... and of a load or unload (docs/xcp.md, "Loading a table")
TABLE_RESULTS = {0: "OK", 2: "another slot holds the loaded table, or no table load area",
                 3: "table inconsistent"}
DOWNLOAD_BYTES = 6  # the data of one DOWNLOAD: MAX_CTO (8, classic CAN) less 2 (docs/xcp.md)
_FMT = {(1, False): "<B", (2, False): "<H", (4, False): "<I", (1, True): "<b", (2, True): "<h",
        (4, True): "<i"}
SEED_PART_BYTES = 6  # the seed or key bytes of one GET_SEED answer / UNLOCK (MAX_CTO - 2)
RESOURCES = (("CAL/PAG", "calpag", 0x01), ("DAQ", "daq", 0x04))  # what the slave protects
KEY_BYTES = xcp_key.KEY_BYTES
SECRET_MAX = xcp_key.SECRET_MAX  # as eps-sim's --xcp-secret
_DAQ_TYPE = {(1, False): "U8", (2, False): "U16", (4, False): "U32", (1, True): "I8",
             (2, True): "I16", (4, True): "I32"}


def read_secret(path) -> bytes:
    """The secret of --xcp-secret (spec/xcp_key.read_secret); EcuError (one line) when it
    cannot be read or is empty or too long."""
    try:
        return xcp_key.read_secret(path)
    except xcp_key.SecretError as exc:
        raise EcuError(str(exc)) from None


key_of = xcp_key.key_of  # the key of a seed (spec/xcp_key.py), eps-sim's rule


class XcpRefused(EcuError):
    """A negative response of the slave."""

    def __init__(self, what: str, code: int, name: str, result: int | None = None,
                 results: dict[int, str] | None = None):
        self.code, self.name, self.result = code, name, result
        self.result_text = (results or RESULTS).get(result, "?") if result is not None else ""
        extra = f", slot result {result} ({self.result_text})" if result is not None else ""
        super().__init__(f"{what}: refused with {name} (0x{code:02X}){extra}")


@dataclasses.dataclass(frozen=True)
class Symbol:
    name: str
    address: int
    size: int  # bytes
    signed: bool
    writable: bool
    si_per_lsb: float | None = None  # a parameter's LSB in its SI unit; None: raw
    unit: str = ""

    def decode(self, data: bytes) -> int:
        return struct.unpack(_FMT[(self.size, self.signed)], data)[0]

    def encode(self, raw: int) -> bytes:
        try:
            return struct.pack(_FMT[(self.size, self.signed)], raw)
        except struct.error:
            raise EcuError(f"{self.name}: {raw} does not fit {self.size} byte(s)") from None


def _unit(p) -> str:
    """The SI unit of a parameter: its LSB's unit ("0.001 N·m/deg" -> "N·m/deg"; "" for 1)."""
    parts = p.lsb.split(" ", 1)
    return parts[1] if len(parts) == 2 else ""


def symbols_from_layout() -> dict[str, Symbol]:
    """Every name of the map, from sat_tools.spec.xcp_map (the package's own copy of the map the
    firmware is generated from)."""
    lay = xcp_map.layout()
    out: dict[str, Symbol] = {}
    for s in range(SLOTS):
        for p in PARAMS:
            out[f"set{s}.{p.toml_key}"] = Symbol(f"set{s}.{p.toml_key}", lay.cal_address(s, p.param_id),
                                                 4, True, True, p.si_per_lsb, _unit(p))
            out[f"active{s}.{p.toml_key}"] = Symbol(f"active{s}.{p.toml_key}",
                                                    lay.active_address(s, p.param_id), 4, True, False,
                                                    p.si_per_lsb, _unit(p))
        for k, name in ((xcp_map.COMMAND, "command"), (xcp_map.RESULT, "result"),
                        (xcp_map.FLAGS, "flags")):
            out[f"set{s}.{name}"] = Symbol(f"set{s}.{name}", lay.control_address(s, k), 1, False,
                                           k == xcp_map.COMMAND)
    for f in lay.measurement:
        out[f.name] = Symbol(f.name, f.address, f.size, f.signed, False, None, f.unit)
    for name, _, a2l_type, _ in xcp_map.TABLE_LOAD_HEADER:
        size, signed = xcp_map.TYPES[a2l_type]
        out[f"table_load.{name}"] = Symbol(f"table_load.{name}", lay.table_load_address(name), size,
                                           signed, True)
    for name, a2l_type, _, _ in xcp_map.TABLE_LOAD_ARRAYS:  # an array: its first entry
        size, signed = xcp_map.TYPES[a2l_type]
        out[f"table_load.{name}"] = Symbol(f"table_load.{name}", lay.table_load_address(name), size,
                                           signed, True)
    return out


def table_area(table, lay: xcp_map.Layout | None = None) -> tuple[list[tuple[int, bytes]], str]:
    """What puts a measured table (lut_model.Table, quantity slip_torque, as `sat-gen measured`
    builds it) into the table load area: [(offset in the area, bytes)] of the header up to its
    last field, rounded up to 4 bytes (the reserved bytes in it read 0: write only the runs of
    xcp_map.table_load_header_runs()) and of the arrays the table uses (each a multiple of
    4 bytes, so that BUILD_CHECKSUM can verify it), and a note. A bucket index
    longer than the area's is left out (the ECU then searches: the same values). EcuError when
    the table cannot be loaded."""
    lay = lay or xcp_map.layout()
    if table.quantity != "slip_torque" or table.x_frac_bits != 0:
        raise EcuError("only a measured table (x in mdeg, y in mN·m) can be loaded")
    if table.n > lay.table_load_points:
        raise EcuError(f"the table has {table.n} breakpoints, the ECU's table load area holds "
                       f"{lay.table_load_points}: allow a larger error (--max-error-Nm)")
    note = ""
    bucket = [] if table.bucket is None else [int(b) for b in table.bucket]
    if len(bucket) > lay.table_load_buckets:
        note = (f"without its bucket index ({len(bucket)} entries, the area holds "
                f"{lay.table_load_buckets}): the ECU searches, the same values")
        bucket = []
    uniform = table.kind == "uniform"
    header = bytearray(xcp_map.TABLE_LOAD_HEADER_BYTES)
    fields = {"kind": 0 if uniform else 1, "slope_shift": 0 if uniform else table.slope_shift,
              "bucket_shift": table.bucket_shift if bucket else 0, "n": table.n,
              "n_buckets": len(bucket), "x_step": table.x_step if uniform else 0,
              "x_end": table.x_end}
    for name, off, a2l_type, _ in xcp_map.TABLE_LOAD_HEADER:
        size, signed = xcp_map.TYPES[a2l_type]
        header[off:off + size] = struct.pack(_FMT[(size, signed)], int(fields[name]))
    off, size = xcp_map.table_load_header_runs()[-1]
    writes = [(0, bytes(header[:-(-(off + size) // 4) * 4]))]
    writes.append((lay.table_load_offset("y"), struct.pack(f"<{table.n}i", *(int(v) for v in table.y))))
    if not uniform:
        writes.append((lay.table_load_offset("x"), struct.pack(f"<{table.n}I", *(int(v) for v in table.x))))
        slope = [int(v) for v in table.slope] + [0]  # n - 1 used: one word of padding
        writes.append((lay.table_load_offset("slope"), struct.pack(f"<{table.n}i", *slope)))
    if bucket:
        pad = -len(bucket) % 4
        writes.append((lay.table_load_offset("bucket"), bytes(bucket + [0] * pad)))
    return writes, note


@dataclasses.dataclass(frozen=True)
class Curve:
    """A read-only lookup table of the A2L (a CURVE with its AXIS_PTS): n breakpoints (uint32)
    at x_address, n values (int32) at address; physical = raw * per_lsb."""
    name: str
    address: int
    x_address: int
    n: int
    x_per_lsb: float
    y_per_lsb: float
    doc: str


def symbols_from_a2l(path) -> dict[str, Symbol]:
    """The names of symbols_from_layout() with the addresses, sizes and write access an A2L
    gives them (pya2ldb, the extra [xcp]). EcuError when the A2L cannot be read or lacks one."""
    return load_a2l(path)[0]


def load_a2l(path) -> tuple[dict[str, Symbol], dict[str, Curve], str | None]:
    """(symbols_from_a2l(path), the A2L's CURVEs by name, its EPK or None when it has none)."""
    try:
        import pya2l
        from pya2l import model
    except ImportError:
        raise EcuError(f"--a2l needs pya2ldb, which is not installed: {XCP_EXTRA}") from None
    if not pathlib.Path(path).is_file():
        what = "a folder" if pathlib.Path(path).is_dir() else "no such file"
        raise EcuError(f"cannot read the A2L {path}: {what}")
    try:  # a text file with a PROJECT: else pya2ldb prints its own errors and finds nothing
        head = pathlib.Path(path).read_bytes()
    except OSError as exc:
        raise EcuError(f"cannot read the A2L {path}: {exc.strerror or exc}") from None
    if b"\0" in head or b"/begin PROJECT" not in head:
        raise EcuError(f"cannot read the A2L {path}: not an A2L file (no /begin PROJECT"
                       + (", a NUL byte: a binary file)" if b"\0" in head else ")"))
    # its progress lines (INFO, to stdout, at a level it sets itself) are not sat-host's output
    quiet = logging.getLogger(f"{pya2l.logger.Logger.LOGGER_BASE_NAME}.A2LDB")
    was, quiet.disabled = quiet.disabled, True
    try:
        session = pya2l.import_a2l(str(path), in_memory=True, progress_bar=False, loglevel="ERROR")
    except Exception as exc:  # pya2ldb's own parse errors  # noqa: BLE001
        raise EcuError(f"cannot read the A2L {path}: {exc}".replace("\n", " ")) from None
    finally:
        quiet.disabled = was
    found: dict[str, tuple[int, bool]] = {}
    curves: dict[str, Curve] = {}
    scale = {c.name: (c.coeffs_linear.a if c.coeffs_linear is not None else None)
             for c in session.query(model.CompuMethod).all()}
    axes = {a.name: a for a in session.query(model.AxisPts).all()}
    for c in session.query(model.Characteristic).all():
        found[c.name] = (int(c.address), not c.read_only)
        if c.type == "CURVE" and c.axis_descr and c.axis_descr[0].axis_pts_ref is not None:
            ax = axes.get(c.axis_descr[0].axis_pts_ref.axisPoints)
            if ax is None or scale.get(c.conversion) is None or scale.get(ax.conversion) is None:
                raise EcuError(f"the A2L {path}: CURVE {c.name} without its axis or conversions")
            curves[c.name] = Curve(c.name, int(c.address), int(ax.address), int(ax.maxAxisPoints),
                                   float(scale[ax.conversion]), float(scale[c.conversion]),
                                   c.longIdentifier)
    for m in session.query(model.Measurement).all():
        addr = m.ecu_address.address if m.ecu_address is not None else None
        if addr is not None:
            found[m.name] = (int(addr), False)
    out = {}
    for name, sym in symbols_from_layout().items():
        if name not in found:
            raise EcuError(f"the A2L {path} has no {name}")
        address, writable = found[name]
        out[name] = dataclasses.replace(sym, address=address, writable=writable and sym.writable)
    mod_par = session.query(model.ModPar).first()
    epk = mod_par.epk.identifier if mod_par is not None and mod_par.epk is not None else None
    return out, curves, epk


def _pyxcp():
    try:
        from pyxcp.config import create_application_from_config
        from pyxcp.master import Master
        from pyxcp.types import XcpResponseError, XcpTimeoutError
    except ImportError:
        raise EcuError(f"sat-host xcp needs pyxcp, which is not installed: {XCP_EXTRA}") from None
    return create_application_from_config, Master, XcpResponseError, XcpTimeoutError


class XcpSession:
    """One XCP session on an open python-can bus (the caller's: sat-host opens it from its bus
    options). CONNECT on enter, DISCONNECT on exit."""

    def __init__(self, bus, symbols: dict[str, Symbol], cmd_id: int = 0x7F0, res_id: int = 0x7F1,
                 timeout: float = 1.0, secret: bytes | None = None):
        self.bus, self.symbols = bus, symbols
        self.cmd_id, self.res_id, self.timeout = cmd_id, res_id, timeout
        self.secret = secret  # None: no unlock (the slave's CAL/PAG and DAQ stay locked)
        self.master = None
        self._daq_policy = None

    # --- the session -----------------------------------------------------------------------
    def __enter__(self) -> XcpSession:
        create_app, Master, self._XcpResponseError, self._XcpTimeoutError = _pyxcp()
        logging.getLogger("pyxcp").setLevel(logging.ERROR)
        general = {"disable_error_handling": True, "connect_retries": 0}
        if self.secret is not None:
            secret = self.secret

            def seed_n_key(resource: int, seed: bytes) -> bytes:
                return key_of(secret, resource, seed)

            general["seed_n_key_function"] = seed_n_key
        app = create_app({"Transport": {"CAN": {"can_id_master": self.cmd_id,
                                                "can_id_slave": self.res_id}},
                          "General": general}, log_level=logging.ERROR)
        app.transport.timeout = self.timeout
        from pyxcp.config import set_application
        from pyxcp.daq_stim import DaqOnlinePolicy
        set_application(app)  # else pyxcp's DAQ classes make one of their own from sys.argv

        class _Rows(DaqOnlinePolicy):  # DAQ rows into a list, nothing to disk
            def __init__(self):
                super().__init__([])
                self.rows: list[tuple[float, list[int]]] = []
                self.lock = threading.Lock()

            def initialize(self):
                pass

            def finalize(self):
                pass

            def on_daq_list(self, daq_list, ts0, ts1, payload):
                with self.lock:
                    self.rows.append((time.monotonic(), list(payload)))

        self._daq_policy = _Rows()
        self.master = Master("can", config=app, policy=self._daq_policy, transport_layer_interface=self.bus)
        self.master.transport.connect()  # the transport's listener on the bus (Master.__enter__)
        try:
            self._call("CONNECT", self.master.connect)
            self._call("GET_COMM_MODE_INFO", self.master.getCommModeInfo)
            self.unlock()
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def __exit__(self, *exc) -> None:
        if self.master is not None:
            try:
                self.master.disconnect()
            except Exception:  # the session ends either way; the exception in flight matters
                pass
            self.master.close()
            self.master = None

    def _call(self, what: str, fn, *args):
        try:
            return fn(*args)
        except self._XcpResponseError as exc:
            code = exc.args[0]
            raise XcpRefused(what, int(code), str(code)) from None
        except self._XcpTimeoutError:
            raise NoAnswer(f"{what}: no XCP response within {self.timeout:g} s "
                           f"(CAN ids 0x{self.cmd_id:03X}/0x{self.res_id:03X})") from None

    def protection(self) -> dict[str, bool]:
        """GET_STATUS's protection: {"calpag": locked, "daq": locked}."""
        st = self._call("GET_STATUS", self.master.getStatus).resourceProtectionStatus
        return {name: bool(getattr(st, name)) for _, name, _ in RESOURCES}

    def unlock(self) -> None:
        """Unlocks every locked resource by GET_SEED and UNLOCK with pyxcp's
        seed_n_key_function (the secret's); nothing without a secret. The seed is assembled
        here, as the standard has it (each answer: the bytes not yet sent, then up to 6 of
        them): pyxcp 0.29's cond_unlock counts a seed longer than 12 bytes short over CAN.
        XcpRefused (ERR_ACCESS_LOCKED: a wrong key, the slave has disconnected)."""
        fn = self.master.seed_n_key_function
        if fn is None:
            return
        for label, name, bit in RESOURCES:
            if not self.protection()[name]:
                continue
            r = self._call(f"GET_SEED {label}", self.master.getSeed, 0, bit)
            total, seed = r.length, bytes(r.seed)[:SEED_PART_BYTES]
            while len(seed) < total:
                r = self._call(f"GET_SEED {label}", self.master.getSeed, 1, bit)
                if r.length != total - len(seed):
                    raise EcuError(f"GET_SEED {label}: {r.length} bytes left, expected "
                                   f"{total - len(seed)}")
                seed += bytes(r.seed)[:SEED_PART_BYTES]
            if total == 0:
                continue  # not protected after all
            key = bytes(fn(bit, seed))
            try:
                for k in range(0, len(key), SEED_PART_BYTES):
                    self._call(f"UNLOCK {label}", self.master.unlock, len(key) - k,
                               key[k:k + SEED_PART_BYTES])
            except XcpRefused as exc:
                raise XcpRefused(f"UNLOCK {label} (the secret is not the ECU's: the ECU has "
                                 "ended the session)", exc.code, exc.name) from None

    def identifier(self, id_type: int = 0) -> str:
        return self._call("GET_ID", self.master.identifier, id_type)

    # --- by name ---------------------------------------------------------------------------
    def symbol(self, name: str) -> Symbol:
        try:
            return self.symbols[name]
        except KeyError:
            raise EcuError(f"no XCP object {name!r} (e.g. set0.theta_a_deg, active1.k_t, "
                           "set6.command, state, steer_fl_mNm)") from None

    def read_raw(self, name: str) -> int:
        s = self.symbol(name)
        data = self._call(f"SHORT_UPLOAD {name}", self.master.shortUpload, s.size, s.address)
        return s.decode(bytes(data))

    def write_raw(self, name: str, raw: int) -> None:
        s = self.symbol(name)
        self._call(f"DOWNLOAD {name}", self.master.push, s.address, 0, s.encode(raw))

    def read(self, name: str) -> float | int:
        """A value in its SI unit (parameters) or raw (everything else)."""
        s = self.symbol(name)
        raw = self.read_raw(name)
        return raw if s.si_per_lsb is None else raw * s.si_per_lsb

    # --- parameter sets --------------------------------------------------------------------
    def _key(self, slot: int, key: str) -> str:
        if not 0 <= slot < SLOTS:
            raise EcuError(f"slot {slot}: the ECU has slots 0..{SLOTS - 1}")
        if key not in SPEC:
            raise EcuError(f"no parameter {key!r} (one of {', '.join(SPEC)})")
        return f"{slot}.{key}"

    def read_param(self, slot: int, key: str, active: bool = True) -> float:
        return self.read(("active" if active else "set") + self._key(slot, key))

    def stage_param(self, slot: int, key: str, value: float) -> int:
        """Stages value (SI) rounded to its LSB; returns the raw value. XcpRefused with the
        slot's result byte when the slave refuses it (out of range)."""
        spec = SPEC[self._key(slot, key).split(".", 1)[1]]
        raw = round(value / spec.si_per_lsb)
        try:
            self.write_raw(f"set{slot}.{key}", raw)
        except XcpRefused as exc:
            raise XcpRefused(f"stage set{slot}.{key} = {value:g}", exc.code, exc.name,
                             self.read_raw(f"set{slot}.result")) from None
        return raw

    def commit(self, slot: int) -> None:
        """set<S>.command = 1: the slot's staged set is validated and made active between
        ticks. XcpRefused (with the slot's result byte) when it is refused: the old set stays."""
        self._key(slot, PARAMS[0].toml_key)
        try:
            self.write_raw(f"set{slot}.command", xcp_map.COMMAND_COMMIT)
        except XcpRefused as exc:
            raise XcpRefused(f"commit of set {slot}", exc.code, exc.name,
                             self.read_raw(f"set{slot}.result")) from None

    def read_set(self, slot: int, active: bool = True) -> TireParams | None:
        """The slot's active (or staged) set as raw TireParams; None when it has no active set."""
        if active and not self.read_raw(f"set{slot}.flags") & 1:
            return None
        pre = "active" if active else "set"
        return TireParams(**{p.field: self.read_raw(f"{pre}{slot}.{p.toml_key}") for p in PARAMS})

    def read_curve(self, curve: Curve) -> tuple[list[int], list[int]]:
        """A table's raw breakpoints and values, by UPLOAD (SET_MTA, then frames of 7 bytes)."""
        out = []
        for address, fmt in ((curve.x_address, "<%dI"), (curve.address, "<%di")):
            self._call(f"SET_MTA {curve.name}", self.master.setMta, address)
            data = self._call(f"UPLOAD {curve.name}", self.master.fetch, 4 * curve.n)
            out.append(list(struct.unpack(fmt % curve.n, bytes(data))))
        return out[0], out[1]

    # --- tables ----------------------------------------------------------------------------
    def load_table(self, slot: int, table) -> str:
        """Writes table into the table load area (table_area()), verifies every byte written
        by BUILD_CHECKSUM and loads it as slot's model 3 table (set<S>.command = 3): active
        from the ECU's next tick. Returns table_area()'s note. XcpRefused (with the slot's
        result byte) when the ECU refuses it: the slot keeps its table."""
        self._key(slot, PARAMS[0].toml_key)
        writes, note = table_area(table)
        base = self.symbol("table_load.kind").address
        for off, data in writes:
            parts = ([(at, data[at:at + size]) for at, size in xcp_map.table_load_header_runs()]
                     if off == 0 else [(off, data)])  # the header: not its reserved bytes
            for at, part in parts:
                self._download(base + at, part, "table_load")
        for off, data in writes:
            want = sum(struct.unpack(f"<{len(data) // 4}I", data)) & 0xFFFF_FFFF
            self._call("SET_MTA table_load", self.master.setMta, base + off)
            got = self._call("BUILD_CHECKSUM table_load", self.master.buildChecksum, len(data))
            if int(got.checksum) != want:
                raise EcuError(f"table_load at +{off}: the ECU's checksum 0x{int(got.checksum):08X} "
                               f"is not the written bytes' 0x{want:08X}")
        self._table_command(slot, xcp_map.COMMAND_LOAD_TABLE, "load")
        return note

    def unload_table(self, slot: int) -> None:
        """set<S>.command = 4: the slot's own table again (if it holds the loaded one)."""
        self._key(slot, PARAMS[0].toml_key)
        self._table_command(slot, xcp_map.COMMAND_UNLOAD_TABLE, "unload")

    def _download(self, address: int, data: bytes, what: str) -> None:
        """SET_MTA, then one DOWNLOAD of up to MAX_CTO - 2 bytes at a time, each waiting for its
        answer (pyxcp's push() sends all but the last without waiting, as in block mode, which
        the slave does not have: it runs one command per tick)."""
        self._call(f"SET_MTA {what}", self.master.setMta, address)
        step = DOWNLOAD_BYTES
        for k in range(0, len(data), step):
            self._call(f"DOWNLOAD {what}", self.master.download, data[k:k + step])

    def _table_command(self, slot: int, command: int, what: str) -> None:
        try:
            self.write_raw(f"set{slot}.command", command)
        except XcpRefused as exc:
            result = self.read_raw(f"set{slot}.result")
            raise XcpRefused(f"table {what} of set {slot}", exc.code, exc.name, result,
                             TABLE_RESULTS) from None

    # --- DAQ -------------------------------------------------------------------------------
    def daq(self, names: list[str], seconds: float) -> list[tuple[float, dict[str, int]]]:
        """One DAQ list on event channel 0 (10 ms) with the named measurements, run for
        `seconds`: [(host receive time, {name: value})]."""
        from pyxcp.daq_stim import DaqList
        syms = [self.symbol(n) for n in names]
        for s in syms:
            if s.name.startswith(("set", "active")):
                raise EcuError(f"{s.name}: DAQ takes measurements only (the measurement area)")
        lst = DaqList(name="sat_host", event_num=0, stim=False, enable_timestamps=False,
                      measurements=[(s.name, s.address, 0, _DAQ_TYPE[(s.size, s.signed)]) for s in syms],
                      priority=0, prescaler=1)
        pol = self._daq_policy
        pol.daq_lists, pol.is_predefined = [lst], [False]
        pol.rows.clear()
        self._call("DAQ set-up", pol.setup)
        self._call("START_STOP_SYNCH", pol.start)
        time.sleep(seconds)
        self._call("START_STOP_SYNCH stop", pol.stop)
        order = [h[0] for h in lst.headers]  # pyxcp packs the ODTs in an order of its own
        with pol.lock:
            return [(t, dict(zip(order, vals, strict=True))) for t, vals in pol.rows]
