"""Tire parameter sets in the integer units of lib/ and CAN protocol v1, and the tire catalogue.

One parameter set is written once, in `catalogue/<tire>.toml`, in SI units; everything else
(the C built-in sets, the host tool, the tests) is derived from it here.
"""
from __future__ import annotations

import dataclasses
import enum
import pathlib
import tomllib

CATALOGUE_DIR = pathlib.Path(__file__).parent / "catalogue"


class Status(enum.IntEnum):
    """Mirror of lib/'s sat_status_t (same values)."""

    OK = 0
    NULL = 1
    UNKNOWN_PARAM = 2
    C_THETA_RANGE = 3
    THETA_A_RANGE = 4
    THETA_B_RANGE = 5
    K_T_RANGE = 6
    CONTACT_LEN_RANGE = 7
    PHI_RANGE = 8
    R_N_RANGE = 9
    THETA_ORDER = 10
    NOT_AVAILABLE = 11
    ARG_RANGE = 12
    UNKNOWN_MODEL = 13


@dataclasses.dataclass(frozen=True)
class ParamSpec:
    """One parameter of protocol v1: its id, field, unit of one LSB, range and SI scale."""

    param_id: int
    field: str
    lsb: str
    minimum: int  # 0 means "0 = unknown" is allowed
    maximum: int
    range_status: Status
    si_per_lsb: float  # SI value of one LSB (N·m/deg, deg, 1, m, 1, N)
    toml_key: str


PARAMS: tuple[ParamSpec, ...] = (
    ParamSpec(1, "c_theta_mNm_per_deg", "0.001 N·m/deg", 1, 100_000_000, Status.C_THETA_RANGE, 1e-3, "c_theta_N_m_per_deg"),
    ParamSpec(2, "theta_a_mdeg", "0.001 deg", 1, 45_000, Status.THETA_A_RANGE, 1e-3, "theta_a_deg"),
    ParamSpec(3, "theta_b_mdeg", "0.001 deg", 1, 45_000, Status.THETA_B_RANGE, 1e-3, "theta_b_deg"),
    ParamSpec(4, "k_t_e4", "0.0001", 5_000, 20_000, Status.K_T_RANGE, 1e-4, "k_t"),
    ParamSpec(5, "contact_len_e4_m", "0.0001 m", 0, 20_000, Status.CONTACT_LEN_RANGE, 1e-4, "contact_len_m"),
    ParamSpec(6, "phi_e4", "0.0001", 1, 15_000, Status.PHI_RANGE, 1e-4, "phi"),
    ParamSpec(7, "r_n_N", "1 N", 0, 1_000_000, Status.R_N_RANGE, 1.0, "r_n_N"),
)
PARAM_BY_ID = {p.param_id: p for p in PARAMS}


def check_value(param_id: int, value: int) -> Status:
    """The range rule of one value (what staging checks); mirrors sat_param_check()."""
    spec = PARAM_BY_ID.get(param_id)
    if spec is None:
        return Status.UNKNOWN_PARAM
    if not spec.minimum <= value <= spec.maximum:
        return spec.range_status
    return Status.OK


@dataclasses.dataclass(frozen=True)
class TireParams:
    """A parameter set in lib/'s integer units (the fields of sat_params_t)."""

    c_theta_mNm_per_deg: int
    theta_a_mdeg: int
    theta_b_mdeg: int
    k_t_e4: int
    contact_len_e4_m: int
    phi_e4: int
    r_n_N: int

    def values(self) -> tuple[int, ...]:
        return tuple(getattr(self, s.field) for s in PARAMS)

    def validate(self) -> Status:
        """Whole-set rules in lib/'s order; mirrors sat_params_validate()."""
        for spec in PARAMS:
            status = check_value(spec.param_id, getattr(self, spec.field))
            if status != Status.OK:
                return status
        if self.theta_a_mdeg >= self.theta_b_mdeg:
            return Status.THETA_ORDER
        return Status.OK

    # SI views, in the units of the paper's equations (deg, N·m/deg, m, N).
    @property
    def c_theta(self) -> float:
        return self.c_theta_mNm_per_deg * 1e-3

    @property
    def theta_a(self) -> float:
        return self.theta_a_mdeg * 1e-3

    @property
    def theta_b(self) -> float:
        return self.theta_b_mdeg * 1e-3

    @property
    def k_t(self) -> float:
        return self.k_t_e4 * 1e-4

    @property
    def a(self) -> float:
        return self.contact_len_e4_m * 1e-4

    @property
    def phi(self) -> float:
        return self.phi_e4 * 1e-4

    @property
    def r_n(self) -> float:
        return float(self.r_n_N)


@dataclasses.dataclass(frozen=True)
class Tire:
    name: str
    slot: int
    params: TireParams
    source: pathlib.Path


def _to_lsb(value: float, spec: ParamSpec, where: str) -> int:
    lsb = round(value / spec.si_per_lsb)
    if abs(lsb * spec.si_per_lsb - value) > 1e-9 * max(1.0, abs(value)):
        raise ValueError(f"{where}: {spec.toml_key} = {value} is not a multiple of {spec.lsb}")
    return lsb


def load_tire(path: pathlib.Path) -> Tire:
    """One catalogue file -> Tire; raises ValueError naming the file and key on bad content."""
    data = tomllib.loads(path.read_text())
    missing = [s.toml_key for s in PARAMS if s.toml_key not in data]
    if missing or "name" not in data or "slot" not in data:
        raise ValueError(f"{path}: missing keys {missing + [k for k in ('name', 'slot') if k not in data]}")
    params = TireParams(**{s.field: _to_lsb(float(data[s.toml_key]), s, str(path)) for s in PARAMS})
    status = params.validate()
    if status != Status.OK:
        raise ValueError(f"{path}: invalid parameter set: {status.name}")
    return Tire(str(data["name"]), int(data["slot"]), params, path)


def builtin_tires() -> list[Tire]:
    """The catalogue's tires, ordered by protocol slot (0 = VI-3, 1 = RHS)."""
    tires = sorted((load_tire(p) for p in CATALOGUE_DIR.glob("*.toml")), key=lambda t: t.slot)
    if [t.slot for t in tires] != list(range(len(tires))):
        raise ValueError(f"catalogue slots must be 0..{len(tires) - 1}: {[t.slot for t in tires]}")
    return tires
