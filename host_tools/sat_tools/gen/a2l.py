"""`sat-gen a2l --elf IMAGE [-o FILE.a2l]`: the A2L file (ASAM MCD-2 MC 1.7) of the XCP slave of
a linked firmware image, with the addresses the image carries.

The image holds the map's descriptor, the const object eps_xcp_map of the generated layout
(firmware/src/generated/eps_xcp_layout.c; its layout: xcp_map.MAP_WORDS). read_map() finds
it by the symbol table and reads its bytes from the section holding it (ELF32 little-endian
Cortex-M images, ELF64 x86-64 PIE executables, any ELF with a symbol table);
mismatch() compares it with this source's map (xcp_layout, from data/sat_params.toml);
render() writes the A2L from the image's regions, offsets, strings and DAQ limits and the
source's names, units and ranges.

    read_map(path) -> ImageMap        ImageError (bad input: exit 2)
    mismatch(m, lay, version) -> str  the first difference, "" when the image is of this source
    render(m, lay) -> str             the A2L text

Names (a contract with the host side, sat_tools.host.xcp_master): `set<S>.<key>` the parameter <key>
(the catalogue's TOML key) of slot S in calibration segment 0, `set<S>.command`,
`set<S>.result`, `set<S>.flags` the slot's control bytes, `active<S>.<key>` the active set,
and every field of the measurement area by its xcp_layout name. docs/xcp.md, "The A2L".
"""
from __future__ import annotations

import dataclasses
import decimal
import hashlib
import pathlib
import struct

from .. import resources
from ..model.params import ParamSpec
from ..spec import xcp_map

XCP_EXTRA = "pip install 'sat-tools[xcp]'"
A2ML = "xcp.aml"  # the A2ML of IF_DATA XCP, package data

# The defaults of eps_loop_config_default() (eps_loop.h: EPS_DEFAULT_XCP_CMD_ID, _RES_ID) and
# the bit rate a tool is configured with (the protocol leaves it to the network: docs/protocol.md)
CMD_ID, RES_ID, BAUDRATE = 0x7F0, 0x7F1, 500_000
# The optional commands the slave executes (docs/xcp.md, "Commands": every one but the four
# mandatory CONNECT, DISCONNECT, GET_STATUS, SYNCH)
OPTIONAL_CMDS = ("GET_COMM_MODE_INFO", "GET_ID", "GET_SEED", "UNLOCK", "SET_MTA", "UPLOAD", "SHORT_UPLOAD",
                 "BUILD_CHECKSUM", "DOWNLOAD", "SET_CAL_PAGE", "GET_CAL_PAGE", "SET_DAQ_PTR",
                 "WRITE_DAQ", "SET_DAQ_LIST_MODE", "START_STOP_DAQ_LIST", "START_STOP_SYNCH",
                 "GET_DAQ_PROCESSOR_INFO", "GET_DAQ_RESOLUTION_INFO", "GET_DAQ_EVENT_INFO",
                 "FREE_DAQ", "ALLOC_DAQ", "ALLOC_ODT", "ALLOC_ODT_ENTRY")
# PROTOCOL_LAYER's timeouts T1..T7, ms: the slave answers every command in the tick that reads
# it (T1, T2 for BUILD_CHECKSUM, T6 for CONNECT); T3..T5 are flash programming's (none); T7
# the wait after a busy slave (never busy)
TIMEOUTS_MS = (100, 100, 0, 0, 0, 100, 200)
EVENT_TIME_UNIT_1MS = 6  # GET_DAQ_EVENT_INFO's unit (eps_xcp_daq.c)
COMMAND_VALUES = {0: "none", xcp_map.COMMAND_COMMIT: "commit",
                  xcp_map.COMMAND_DISCARD: "discard", xcp_map.COMMAND_LOAD_TABLE: "load table",
                  xcp_map.COMMAND_UNLOAD_TABLE: "unload table"}
# the flags byte: bit 0 an active set, bit 1 the loaded table
FLAG_VALUES = {0: "no active set", xcp_map.FLAG_ACTIVE: "active set",
               xcp_map.FLAG_TABLE: "no active set, loaded table",
               xcp_map.FLAG_ACTIVE | xcp_map.FLAG_TABLE: "active set, loaded table"}
# RECORD_LAYOUT of each A2L data type of a VALUE or VAL_BLK
RL_OF = {"UBYTE": "RL_UBYTE", "UWORD": "RL_UWORD", "ULONG": "RL_ULONG", "SLONG": "RL_SLONG"}
RESULT_SIGNAL = "SAT_PARAM_ACK.result"  # the result byte's values (docs/xcp.md, "Calibration")


class ImageError(ValueError):
    """The image cannot be read as a firmware image with the descriptor (exit 2)."""


@dataclasses.dataclass(frozen=True)
class Lut:
    """The header of a sat_lut_t in the image (sat/sat_lut.h: the members before its pointers)."""

    kind: int  # SAT_LUT_UNIFORM 0, SAT_LUT_NONUNIFORM 1
    quantity: int  # SAT_LUT_QTY_NORMALIZED 0 (x 2^-x_frac_bits, y Q30), SAT_LUT_QTY_SLIP_TORQUE 1
    x_frac_bits: int
    n: int
    x_step: int
    x_end: int


LUT_HEADER = "BBBBH2xII"  # kind, quantity, x_frac_bits, slope_shift, n, x_step, x_end
Y_FRAC_BITS, Y_ABS_MAX = 30, 1 << 30  # SAT_LUT_NORM_Y_FRAC_BITS, SAT_LUT_Y_ABS_MAX


@dataclasses.dataclass(frozen=True)
class ImageMap:
    """The descriptor as an image holds it, and where."""

    words: dict[str, int]  # every member of xcp_map.MAP_WORDS
    regions: tuple[tuple[int, int], ...]  # (base, size) in xcp_map.REGION_KEYS order
    params: tuple[int, ...]  # the offset of every parameter in a slot, param_id order
    fields: tuple[tuple[int, int], ...]  # (offset, size | MAP_SIGNED) per measurement field
    strings: tuple[str, str, str]  # id text (GET_ID type 0, the EPK), A2L name, event name
    luts: dict[str, Lut | None]  # the header of every table of the source's map, by its C name
    image: str  # the file's name
    sha256: str
    elf: str  # "ELF32 little-endian ARM", ...
    symbol_address: int  # of eps_xcp_map in the image
    section: str

    def region(self, key: str) -> tuple[int, int]:
        return self.regions[xcp_map.REGION_KEYS.index(key)]


# --- reading the image ----------------------------------------------------------------------

def _elftools():
    try:
        from elftools.common.exceptions import ELFError
        from elftools.elf.elffile import ELFFile
        from elftools.elf.sections import SymbolTableSection
    except ImportError:
        raise ImageError(f"the A2L needs pyelftools, which is not installed: {XCP_EXTRA}") from None
    return ELFFile, ELFError, SymbolTableSection


def _symbol_bytes(elf, tables, name: str, size: int | None = None) -> tuple[bytes, dict] | None:
    """The bytes of the object `name` (its st_size, or size) from its section, and where."""
    syms = [sym for t in tables for sym in (t.get_symbol_by_name(name) or [])]
    syms = [s for s in syms if isinstance(s["st_shndx"], int) and s["st_size"] > 0]
    if not syms:
        return None
    sym = syms[0]
    sec = elf.get_section(sym["st_shndx"])
    if sec["sh_type"] == "SHT_NOBITS":
        raise ImageError(f"{name} is in {sec.name}, a section without contents")
    start = sym["st_value"] - (sec["sh_addr"] if elf["e_type"] != "ET_REL" else 0)
    n = sym["st_size"] if size is None else size
    data = sec.data()[start:start + n]
    if start < 0 or len(data) != n:
        raise ImageError(f"{name} lies outside its section {sec.name}")
    return data, {"symbol_address": sym["st_value"], "section": sec.name}


def read_map(path: pathlib.Path, luts: tuple[str, ...] = ()) -> ImageMap:
    """The descriptor eps_xcp_map of the ELF image at path, and the headers of the tables luts
    (None for one the image lacks). ImageError: no such file, not an ELF image, no symbol table
    or no symbol eps_xcp_map, not in a section with contents, a wrong magic, a descriptor
    shorter than its own counts say. OSError from reading."""
    ELFFile, ELFError, SymbolTableSection = _elftools()
    blob = pathlib.Path(path).read_bytes()
    import io

    try:
        elf = ELFFile(io.BytesIO(blob))
        tables = [s for s in elf.iter_sections() if isinstance(s, SymbolTableSection)]
        endian = "<" if elf.little_endian else ">"
        try:
            found = _symbol_bytes(elf, tables, xcp_map.MAP_SYMBOL)
            if found is None:
                raise ImageError("no symbol table (a stripped image?)" if not tables else
                                 f"no symbol {xcp_map.MAP_SYMBOL} (not an image of the "
                                 "firmware's XCP slave)")
            data, where = found
            headers: dict[str, Lut | None] = {}
            for name in luts:
                got = _symbol_bytes(elf, tables, name, struct.calcsize(LUT_HEADER))
                headers[name] = None if got is None else Lut(*(
                    v for i, v in enumerate(struct.unpack(endian + LUT_HEADER, got[0])) if i != 3))
        except ImageError as exc:
            raise ImageError(f"{path}: {exc}") from None
        elf_text = (f"ELF{elf.elfclass} {'little' if elf.little_endian else 'big'}-endian "
                    f"{elf['e_machine'].removeprefix('EM_')}")
        where.update(image=pathlib.Path(path).name, sha256=hashlib.sha256(blob).hexdigest(),
                     elf=elf_text, luts=headers)
    except ELFError as exc:
        raise ImageError(f"{path}: not an ELF image ({exc})") from None
    return _parse(data, endian, str(path), where)


def _parse(data: bytes, endian: str, path: str, where: dict) -> ImageMap:
    pos = 0

    def take(n: int) -> tuple[int, ...]:
        nonlocal pos
        if pos + 4 * n > len(data):
            raise ImageError(f"{path}: {xcp_map.MAP_SYMBOL} has {len(data)} bytes, fewer than "
                             "its own counts need")
        out = struct.unpack_from(f"{endian}{n}I", data, pos)
        pos += 4 * n
        return out

    names = [name for name, _, _ in xcp_map.MAP_WORDS]
    if len(data) < 4:
        raise ImageError(f"{path}: {xcp_map.MAP_SYMBOL} has {len(data)} bytes")
    (magic,) = struct.unpack_from(f"{endian}I", data, 0)
    if magic != xcp_map.MAP_MAGIC:
        raise ImageError(f"{path}: {xcp_map.MAP_SYMBOL} has the magic 0x{magic:08X}, not "
                         f"0x{xcp_map.MAP_MAGIC:08X} (not the descriptor of the XCP map)")
    words = dict(zip(names, take(len(names)), strict=True))
    if words["version"] != xcp_map.MAP_VERSION:  # another layout: the counts are not known
        return ImageMap(words, (), (), (), ("", "", ""), **where)
    (n,) = take(1)
    flat = take(2 * min(n, 64))
    regions = tuple(zip(flat[::2], flat[1::2], strict=True))
    (n,) = take(1)
    params = take(min(n, 64))
    (n,) = take(1)
    flat = take(2 * min(n, 255))
    fields = tuple(zip(flat[::2], flat[1::2], strict=True))
    strings = []
    keys = ("ID_TEXT", "A2L_NAME", "EVENT_NAME")
    for k in keys:
        i = xcp_map.REGION_KEYS.index(k)
        size = regions[i][1] + 1 if i < len(regions) and regions[i][1] < 256 else 0
        raw = data[pos:pos + size]
        if size == 0 or len(raw) != size or raw[-1] != 0 or not raw[:-1].isascii():
            raise ImageError(f"{path}: {xcp_map.MAP_SYMBOL}: no {k.lower()} string of its "
                             "region's length")
        strings.append(raw[:-1].decode("ascii"))
        pos += size
    if words["bytes"] != len(data) or pos > len(data):
        raise ImageError(f"{path}: {xcp_map.MAP_SYMBOL} has {len(data)} bytes, its member "
                         f"bytes says {words['bytes']}")
    return ImageMap(words, regions, tuple(params), fields, tuple(strings), **where)


def _type_name(t: int) -> str:
    size, signed = t & 0xFF, bool(t & xcp_map.MAP_SIGNED)
    for name, spec in xcp_map.TYPES.items():
        if spec == (size, signed):
            return name
    return f"type 0x{t:X}"


def mismatch(m: ImageMap, lay: xcp_map.Layout, version: str) -> str:
    """The first difference of the image's descriptor from this source's map at sat.h's
    version, as one phrase; "" when there is none."""
    want = lay.map_expected(version)
    for name, _, compared in xcp_map.MAP_WORDS:
        if compared and m.words[name] != want[name]:
            return f"{name} {m.words[name]}, this source's {want[name]}"
    for what, have, exp in (("regions", m.regions, want["regions"]), ("parameters", m.params, want["params"]),
                            ("measurement fields", m.fields, want["fields"])):
        if len(have) != len(exp):
            return f"{len(have)} {what}, this source's {len(exp)}"
    for k, r, (base, size), (wb, ws) in zip(xcp_map.REGION_KEYS, lay.regions(version), m.regions,
                                            want["regions"], strict=True):
        if (base, size) != (wb, ws):
            return (f"region {k} ({r.name}) at 0x{base:08X}, {size} bytes; this source's "
                    f"0x{wb:08X}, {ws} bytes")
    for p, have, exp in zip(lay.params, m.params, want["params"], strict=True):
        if have != exp:
            return f"parameter {p.toml_key} at offset {have} in a slot, this source's {exp}"
    for f, have, exp in zip(lay.measurement, m.fields, want["fields"], strict=True):
        if have != exp:
            return (f"measurement field {f.name} at +{have[0]} ({_type_name(have[1])}), this "
                    f"source's +{exp[0]} ({_type_name(exp[1])})")
    epk = lay.split_id(m.strings[0])
    if epk is None or epk[0] != version:
        return (f"GET_ID type 0 text {m.strings[0]!r}, this source's "
                f"{lay.id_string(version, 'x' * xcp_map.BUILD_ID_DIGITS)!r} (x: the build's identity)")
    for what, have, exp in zip(("A2L name", "event name"), m.strings[1:], want["strings"][1:],
                               strict=True):
        if have != exp:
            return f"{what} {have!r}, this source's {exp!r}"
    for tb in lay.tables:
        h = m.luts.get(tb.lut)
        if h is None:
            return f"no table {tb.lut}"
        if 8 * h.n > lay.table_stride or h.kind not in (0, 1) or h.quantity not in (0, 1):
            return f"table {tb.lut} (kind {h.kind}, {h.n} entries) does not fit its {lay.table_stride} bytes"
    return ""


# --- the A2L --------------------------------------------------------------------------------

_ASCII = {"θ": "theta", "φ": "phi", "·": "", "µ": "u", "≤": "<=", "≥": ">=", "–": "-", "—": "-",
          "→": "->", "×": "x"}


def _ascii(text: str) -> str:
    out = "".join(_ASCII.get(c, c) for c in text)
    return out.encode("ascii", "replace").decode("ascii")


def _q(text: str) -> str:
    """An A2L string: ASCII, with its quotes and backslashes escaped."""
    return '"' + _ascii(text).replace("\\", "\\\\").replace('"', '\\"') + '"'


def _unit(p: ParamSpec) -> str:
    """The physical unit of a parameter: its LSB's unit ("0.001 N·m/deg" -> "Nm/deg")."""
    parts = p.lsb.split(" ", 1)
    return _ascii(parts[1]) if len(parts) == 2 else ""


def _num(d: decimal.Decimal) -> str:
    text = format(d.normalize(), "f")
    return text if text != "-0" else "0"


@dataclasses.dataclass(frozen=True)
class _Scale:
    name: str
    factor: decimal.Decimal
    unit: str
    decimals: int


def _scale(p: ParamSpec) -> _Scale:
    factor = decimal.Decimal(repr(p.si_per_lsb))
    decimals = max(0, -factor.normalize().as_tuple().exponent)
    unit = _unit(p)
    ident = (unit or "1").replace("/", "_per_")
    ident = "".join(c if c.isalnum() or c == "_" else "_" for c in ident)
    return _Scale(f"CM_{ident}" + (f"_e{decimals}" if decimals else ""), factor, unit, decimals)


def _limits(p: ParamSpec) -> tuple[str, str]:
    s = _scale(p)
    return _num(p.minimum * s.factor), _num(p.maximum * s.factor)


def _dbc_values(signal: str) -> dict[int, str]:
    """The value table of a DBC signal "MESSAGE.signal" (the protocol's DBC)."""
    import cantools

    msg, sig = signal.split(".", 1)
    db = cantools.database.load_file(str(resources.dbc()), strict=True)
    choices = db.get_message_by_name(msg).get_signal_by_name(sig).choices or {}
    return {int(k): str(v) for k, v in choices.items()}


def _type_limits(a2l_type: str) -> tuple[int, int]:
    size, signed = xcp_map.TYPES[a2l_type]
    return (-(1 << (8 * size - 1)), (1 << (8 * size - 1)) - 1) if signed else (0, (1 << (8 * size)) - 1)


def _block(kind: str, head: str, body: list[str], indent: str) -> list[str]:
    inner = indent + "  "
    return [f"{indent}/begin {kind} {head}".rstrip(), *(inner + b for b in body), f"{indent}/end {kind}"]


def _vtab(name: str, doc: str, values: dict[int, str]) -> list[str]:
    pairs = [f"{k} {_q(v)}" for k, v in sorted(values.items())]
    return _block("COMPU_VTAB", f"{name} {_q(doc)} TAB_VERB {len(pairs)}",
                  [*pairs, 'DEFAULT_VALUE "?"'], "    ")


def _verbal(name: str, doc: str, vtab: str) -> list[str]:
    return _block("COMPU_METHOD", f'{name} {_q(doc)} TAB_VERB "%.0" ""', [f"COMPU_TAB_REF {vtab}"], "    ")


def _linear(name: str, doc: str, factor: decimal.Decimal, decimals: int, unit: str) -> list[str]:
    return _block("COMPU_METHOD", f'{name} {_q(doc)} LINEAR "%{12 + decimals}.{decimals}" {_q(unit)}',
                  [f"COEFFS_LINEAR {_num(factor)} 0"], "    ")


def _char(name: str, doc: str, address: int, layout: str, conv: str, low: str, high: str,
          read_only: bool) -> list[str]:
    body = ["READ_ONLY"] if read_only else []
    return _block("CHARACTERISTIC", f"{name} {_q(doc)} VALUE 0x{address:08X} {layout} 0 {conv} {low} {high}",
                  body, "    ")


def _measurement_conv(f: xcp_map.Field) -> str:
    if f.values:
        return f"CM_{f.name}"
    if f.unit:
        return f"CM_{_ascii(f.unit)}"
    return "NO_COMPU_METHOD"


def _segments(m: ImageMap) -> list[str]:
    """The MEMORY_SEGMENTs of MOD_PAR: one per region; segment 0's two pages."""
    w = m.words
    pages = [
        *_block("CHECKSUM", "XCP_ADD_44", [f"MAX_BLOCK_SIZE {w['checksum_max_bytes']}"], ""),
        "DEFAULT_PAGE_NUMBER 0",
        *_block("PAGE", "0 ECU_ACCESS_DONT_CARE XCP_READ_ACCESS_DONT_CARE XCP_WRITE_ACCESS_DONT_CARE",
                [], ""),
        *_block("PAGE", "1 ECU_ACCESS_NOT_ALLOWED XCP_READ_ACCESS_DONT_CARE XCP_WRITE_ACCESS_NOT_ALLOWED",
                [], ""),
    ]
    seg0 = _block("IF_DATA", "XCP", _block("SEGMENT", "0 2 0 0 0", pages, ""), "")
    rows = [
        ("CAL", "cal_segment0", "calibration segment 0: page 0 the working page (RAM, the staged sets), "
         "page 1 the reference page (read only, the sets at start)", "DATA RAM", seg0),
        ("CTRL", "slot_control", "per slot: command, result, flags", "VARIABLES RAM", []),
        ("ACTIVE", "active_sets", "per slot the active set (read only)", "VARIABLES RAM", []),
        ("MEAS", "measurement", "the measurement area (read only, DAQ)", "VARIABLES RAM", []),
        ("ID_TEXT", "epk", "GET_ID type 0: the EPK", "VARIABLES ROM", []),
        ("A2L_NAME", "a2l_name", "GET_ID type 1: the A2L file's name", "VARIABLES ROM", []),
        ("EVENT_NAME", "event_name", "the name of event channel 0", "VARIABLES ROM", []),
        ("TABLES", "tables", "the lookup tables of lib/ (read only)", "DATA ROM", []),
        ("TABLE_LOAD", "table_load", "the table load area: a measured table to load into a slot",
         "DATA RAM", []),
    ]
    if [r[0] for r in rows] != list(xcp_map.REGION_KEYS):
        raise AssertionError("gen_a2l: a region without its MEMORY_SEGMENT")
    out: list[str] = []
    for key, name, doc, kind, ifdata in rows:
        base, size = m.region(key)
        out += _block("MEMORY_SEGMENT", f"{name} {_q(doc)} {kind} INTERN 0x{base:08X} 0x{size:X} "
                      "-1 -1 -1 -1 -1", ifdata, "")
    return out


def _if_data_xcp(m: ImageMap, cmd_id: int, res_id: int, baudrate: int,
                 seed_key_function: str | None = None) -> list[str]:
    """The module's IF_DATA XCP: protocol layer (with GET_SEED and UNLOCK, and the seed & key
    function the tool loads when one is named), DAQ, PAG, the CAN transport layer."""
    w = m.words
    protocol = [f"0x0100 {' '.join(str(t) for t in TIMEOUTS_MS)} {w['max_cto']} {w['max_dto']} "
                "BYTE_ORDER_MSB_LAST ADDRESS_GRANULARITY_BYTE",
                *(f"OPTIONAL_CMD {c}" for c in OPTIONAL_CMDS)]
    if seed_key_function is not None:
        protocol.append(f"SEED_AND_KEY_EXTERNAL_FUNCTION {_q(seed_key_function)}")
    name = m.strings[2]
    event = _block("EVENT", f"{_q(name)} {_q(name[:8])} 0 DAQ {w['max_daq']} {w['event_period_ms']} "
                   f"{EVENT_TIME_UNIT_1MS} 0", ["CONSISTENCY EVENT"], "")
    daq = [f"DYNAMIC {w['max_daq']} 1 0 OPTIMISATION_TYPE_DEFAULT ADDRESS_EXTENSION_DAQ "
           f"IDENTIFICATION_FIELD_TYPE_ABSOLUTE GRANULARITY_ODT_ENTRY_SIZE_DAQ_BYTE {w['max_dto'] - 1} "
           "NO_OVERLOAD_INDICATION",
           "PRESCALER_SUPPORTED", f"MAX_DAQ_TOTAL {w['max_daq']}", f"MAX_ODT_TOTAL {w['max_odt']}",
           f"MAX_ODT_DAQ_TOTAL {w['max_odt']}", f"MAX_ODT_ENTRIES_TOTAL {w['max_odt_entries']}",
           f"MAX_ODT_ENTRIES_DAQ_TOTAL {w['max_odt_entries']}", *event]
    can = [f"CAN_ID_MASTER 0x{cmd_id:X}", f"CAN_ID_SLAVE 0x{res_id:X}", f"BAUDRATE {baudrate}"]
    return _block("IF_DATA", "XCP", [*_block("PROTOCOL_LAYER", "", protocol, ""), *_block("DAQ", "", daq, ""),
                                     *_block("PAG", "1", [], ""), *_block("XCP_ON_CAN", "0x0100", can, "")],
                  "    ")


def _lut_scales(h: Lut) -> tuple[tuple[str, decimal.Decimal, str], tuple[str, decimal.Decimal, str]]:
    """(name, factor, unit) of a table's x and y."""
    if h.quantity == 1:  # SAT_LUT_QTY_SLIP_TORQUE: mdeg -> deg, mN·m -> Nm
        milli = decimal.Decimal("0.001")
        return ("CM_lut_x_mdeg", milli, "deg"), ("CM_lut_y_mNm", milli, "Nm")
    x = decimal.Decimal(1) / (1 << h.x_frac_bits)
    return (f"CM_lut_x_q{h.x_frac_bits}", x, ""), (f"CM_lut_y_q{Y_FRAC_BITS}",
                                                   decimal.Decimal(1) / (1 << Y_FRAC_BITS), "")


def _tables(m: ImageMap, lay: xcp_map.Layout) -> tuple[list[str], list[str], list[str]]:
    """The tables region: (COMPU_METHODs, AXIS_PTS, CURVE CHARACTERISTICs) of every table."""
    base, _ = m.region("TABLES")
    conv: dict[str, list[str]] = {}
    axes: list[str] = []
    curves: list[str] = []
    for k, tb in enumerate(lay.tables):
        h = m.luts[tb.lut]
        (xn, xf, xu), (yn, yf, yu) = _lut_scales(h)
        for name, factor, unit in ((xn, xf, xu), (yn, yf, yu)):
            places = max(0, -factor.normalize().as_tuple().exponent)
            conv.setdefault(name, _linear(name, f"a table's raw {_num(factor)} {unit or '(1)'} per LSB",
                                          factor, min(places, 9), unit))
        addr = base + m.words["table_stride"] * k
        x_end, y_max = _num(h.x_end * xf), _num(Y_ABS_MAX * yf)
        layout = "uniform" if h.kind == 0 else "non-uniform"
        axes += _block("AXIS_PTS", f"{tb.lut}.x {_q(f'the breakpoints of {tb.lut} ({layout}, {h.n})')} "
                       f"0x{addr:08X} NO_INPUT_QUANTITY RL_AXIS_ULONG 0 {xn} {h.n} 0 {x_end}",
                       ["READ_ONLY"], "    ")
        descr = _block("AXIS_DESCR", f"COM_AXIS NO_INPUT_QUANTITY {xn} {h.n} 0 {x_end}",
                       [f"AXIS_PTS_REF {tb.lut}.x"], "")
        curves += _block("CHARACTERISTIC", f"{tb.lut} {_q(tb.doc)} CURVE 0x{addr + 4 * h.n:08X} "
                         f"RL_CURVE_SLONG 0 {yn} -{y_max} {y_max}", ["READ_ONLY", *descr], "    ")
    return [line for c in conv.values() for line in c], axes, curves


def _table_load(m: ImageMap) -> tuple[list[str], list[str]]:
    """The CHARACTERISTICs of the table load area (header VALUEs, array VAL_BLKs), their names."""
    base, _ = m.region("TABLE_LOAD")
    w = m.words
    out: list[str] = []
    names: list[str] = []
    for name, off, a2l_type, doc in xcp_map.TABLE_LOAD_HEADER:
        names.append(f"table_load.{name}")
        low, high = _type_limits(a2l_type)
        out += _char(names[-1], f"the table load area's header: {doc}", base + off, RL_OF[a2l_type],
                     "NO_COMPU_METHOD", str(low), str(high), False)
    off = xcp_map.TABLE_LOAD_HEADER_BYTES
    for name, a2l_type, size, doc in xcp_map.TABLE_LOAD_ARRAYS:
        count = w["table_load_buckets"] if name == "bucket" else w["table_load_points"]
        names.append(f"table_load.{name}")
        low, high = _type_limits(a2l_type)
        out += _block("CHARACTERISTIC", f"{names[-1]} {_q(f'the table load area: {doc}')} VAL_BLK "
                      f"0x{base + off:08X} {RL_OF[a2l_type]} 0 NO_COMPU_METHOD {low} {high}",
                      [f"MATRIX_DIM {count}"], "    ")
        off += size * count
    return out, names


def _slots(m: ImageMap, lay: xcp_map.Layout) -> tuple[list[str], list[list[str]]]:
    """The CHARACTERISTICs of the slots and the names of each slot's."""
    w = m.words
    cal_base, _ = m.region("CAL")
    ctrl_base, _ = m.region("CTRL")
    active_base, _ = m.region("ACTIVE")
    stride, ctrl_stride = w["slot_stride"], w["ctrl_stride"]
    out: list[str] = []
    slot_names: list[list[str]] = []
    control = (("command", w["ctrl_command"], "CM_command", str(max(COMMAND_VALUES)), False),
               ("result", w["ctrl_result"], "CM_result", "255", True),
               ("flags", w["ctrl_flags"], "CM_flags", "255", True))
    for s in range(w["slots"]):
        names = []
        for p, off in zip(lay.params, m.params, strict=True):
            low, high = _limits(p)
            doc = (f"slot {s}: {p.symbol}, {p.description} ({p.name}, param_id {p.param_id}; "
                   f"{p.physical}); the staged value")
            names.append(f"set{s}.{p.toml_key}")
            out += _char(names[-1], doc, cal_base + stride * s + off, "RL_SLONG", _scale(p).name, low,
                         high, False)
        for key, byte, conv, high, read_only in control:
            names.append(f"set{s}.{key}")
            out += _char(names[-1], f"slot {s}: " + xcp_map.CONTROL_BYTES[byte],
                         ctrl_base + ctrl_stride * s + byte, "RL_UBYTE", conv, "0", high, read_only)
        for p, off in zip(lay.params, m.params, strict=True):
            low, high = _limits(p)
            names.append(f"active{s}.{p.toml_key}")
            out += _char(names[-1], f"slot {s}: {p.symbol}, {p.description}; the active value (read only)",
                         active_base + stride * s + off, "RL_SLONG", _scale(p).name, low, high, True)
        slot_names.append(names)
    return out, slot_names


def _conversions(lay: xcp_map.Layout) -> list[str]:
    """COMPU_METHODs of the parameters and measurements, COMPU_VTABs, RECORD_LAYOUTs."""
    out: list[str] = []
    scales: dict[str, _Scale] = {}
    for p in lay.params:
        scales.setdefault(_scale(p).name, _scale(p))
    for s in scales.values():
        out += _linear(s.name, f"raw {_num(s.factor)} {s.unit or '(1)'} per LSB", s.factor, s.decimals,
                       s.unit)
    for unit in sorted({f.unit for f in lay.measurement if f.unit and not f.values}):
        out += _linear(f"CM_{_ascii(unit)}", f"1 {unit} per LSB", decimal.Decimal(1), 0, _ascii(unit))
    vtabs = [(f"VT_{f.name}", f"{f.name}: {f.values}", _dbc_values(f.values), f"CM_{f.name}")
             for f in lay.measurement if f.values]
    vtabs += [("VT_command", "a slot's command byte", COMMAND_VALUES, "CM_command"),
              ("VT_result", f"a slot's result byte: {RESULT_SIGNAL}", _dbc_values(RESULT_SIGNAL),
               "CM_result"),
              ("VT_flags", "a slot's flags: bit 0 an active set, bit 1 the loaded table", FLAG_VALUES,
               "CM_flags")]
    for vt, doc, _, cm in vtabs:
        out += _verbal(cm, doc, vt)
    for vt, doc, values, _ in vtabs:
        out += _vtab(vt, doc, values)
    return out


def render(m: ImageMap, lay: xcp_map.Layout, cmd_id: int = CMD_ID, res_id: int = RES_ID,
           baudrate: int = BAUDRATE, seed_key_function: str | None = None) -> str:
    """The A2L file of the image m (whose descriptor mismatch() found equal to lay);
    seed_key_function: the name of the tool's seed & key library (SEED_AND_KEY_EXTERNAL_FUNCTION,
    the integrator's; None: not named)."""
    w = m.words
    version = lay.split_id(m.strings[0])[0]  # mismatch() has checked the EPK's form
    name = lay.a2l_name
    aml = resources.data_file(A2ML).read_text(encoding="ascii").splitlines()
    out: list[str] = [
        "/* GENERATED by `sat-gen a2l` from the firmware image, do not edit: the A2L file (ASAM",
        "   MCD-2 MC 1.7) of the XCP-on-CAN slave of the firmware core (docs/xcp.md, \"The A2L\").",
        f"   image {m.image}, sha256 {m.sha256}",
        f"   {m.elf}; the map's descriptor {xcp_map.MAP_SYMBOL} at 0x{m.symbol_address:X} in "
        f"{m.section}, version {w['version']}",
        "   Every address is an XCP address of the slave's virtual map (extension 0), as the",
        "   descriptor gives it. CAL/PAG and DAQ are protected after CONNECT: GET_SEED and UNLOCK",
        "   (docs/xcp.md, \"Protection\"). */",
        "ASAP2_VERSION 1 71",
        f"/begin PROJECT {name} {_q('SAT ECU: the XCP slave of the firmware core')}",
        *_block("HEADER", _q(f"{name} {version}"), [f'VERSION "{version}"', f"PROJECT_NO {name}"], "  "),
        f"  /begin MODULE {name} {_q('the ECU: calibration of the parameter slots, DAQ of the loop')}",
        "    /begin A2ML",
        *("      " + line if line else "" for line in aml),
        "    /end A2ML",
        *_block("MOD_COMMON", _q("Intel byte order; every datum on its natural alignment"),
                ["BYTE_ORDER MSB_LAST", "ALIGNMENT_BYTE 1", "ALIGNMENT_WORD 2", "ALIGNMENT_LONG 4",
                 "ALIGNMENT_INT64 8", "ALIGNMENT_FLOAT32_IEEE 4", "ALIGNMENT_FLOAT64_IEEE 8"], "    "),
    ]
    epk_addr, _ = m.region("ID_TEXT")
    mod_par = [f"VERSION {_q(version)}", f"ADDR_EPK 0x{epk_addr:08X}", f"EPK {_q(m.strings[0])}",
               f"ECU {_q(name)}", "NO_OF_INTERFACES 1", *_segments(m)]
    out += _block("MOD_PAR", _q("the XCP map of the image"), mod_par, "    ")
    out += _if_data_xcp(m, cmd_id, res_id, baudrate, seed_key_function)
    table_conv, axes, curves = _tables(m, lay)
    out += _conversions(lay) + table_conv
    for rl, body in (("RL_SLONG", "FNC_VALUES 1 SLONG ROW_DIR DIRECT"),
                     ("RL_UBYTE", "FNC_VALUES 1 UBYTE ROW_DIR DIRECT"),
                     ("RL_UWORD", "FNC_VALUES 1 UWORD ROW_DIR DIRECT"),
                     ("RL_ULONG", "FNC_VALUES 1 ULONG ROW_DIR DIRECT"),
                     ("RL_CURVE_SLONG", "FNC_VALUES 1 SLONG COLUMN_DIR DIRECT"),
                     ("RL_AXIS_ULONG", "AXIS_PTS_X 1 ULONG INDEX_INCR DIRECT")):
        out += _block("RECORD_LAYOUT", rl, [body], "    ")
    chars, slot_names = _slots(m, lay)
    load_chars, load_names = _table_load(m)
    out += chars + load_chars + curves + axes

    # the measurement area
    meas_base, _ = m.region("MEAS")
    event_ifdata = _block("IF_DATA", "XCP", _block("DAQ_EVENT", "FIXED_EVENT_LIST", ["EVENT 0"], ""), "")
    for f, (off, _t) in zip(lay.measurement, m.fields, strict=True):
        low, high = _type_limits(f.a2l_type)
        if f.values:
            values = _dbc_values(f.values)
            low, high = min(values), max(values)
        out += _block("MEASUREMENT", f"{f.name} {_q(f.doc)} {f.a2l_type} {_measurement_conv(f)} 0 0 {low} "
                      f"{high}", [f"ECU_ADDRESS 0x{meas_base + off:08X}", *event_ifdata], "    ")

    # groups and functions
    stats = [f.name for f in lay.measurement if "->stats." in f.source]
    loop = [f.name for f in lay.measurement if f.name not in stats]
    luts = [n for tb in lay.tables for n in (tb.lut, f"{tb.lut}.x")]
    groups = [
        ("calibration", "the parameter slots: per slot its staged set, control bytes and active set",
         True, "SUB_GROUP", [f"slot{s}" for s in range(w["slots"])]),
        *((f"slot{s}", f"parameter slot {s}", False, "REF_CHARACTERISTIC", names)
          for s, names in enumerate(slot_names)),
        ("measurements", "the loop: state and steering torque", True, "REF_MEASUREMENT", loop),
        ("statistics", "the counters of the loop and of the XCP slave", True, "REF_MEASUREMENT", stats),
        ("tables", "the lookup tables of lib/ (read only)", True, "REF_CHARACTERISTIC", luts),
        ("table_load", "a measured table to load into a slot (its command byte 3; docs/xcp.md)", True,
         "REF_CHARACTERISTIC", load_names),
    ]
    for group, doc, root, kind, refs in groups:
        out += _block("GROUP", f"{group} {_q(doc)}{' ROOT' if root else ''}", _block(kind, "", refs, ""),
                      "    ")
    staged = [n for names in slot_names for n in names if n.startswith("set")]
    shown = [n for names in slot_names for n in names if n.startswith("active")]
    doc = _q("the parameter slots (SAT_PARAM_WRITE: stage, commit, discard)")
    out += _block("FUNCTION", f"eps_params {doc}",
                  [*_block("DEF_CHARACTERISTIC", "", staged, ""),
                   *_block("REF_CHARACTERISTIC", "", shown, "")], "    ")
    out += _block("FUNCTION", f"eps_loop {_q('the loop tick: its state, steering torque and counters')}",
                  _block("OUT_MEASUREMENT", "", loop + stats, ""), "    ")
    out += ["  /end MODULE", "/end PROJECT", ""]
    return "\n".join(out)
