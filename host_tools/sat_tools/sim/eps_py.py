"""ctypes binding of libeps_py.so (firmware/py/eps_py.c): the firmware core's E2E, codec and
loop on its fake port (with the grip estimator of eps-sim's --tire and --vehicle files, read by
eps-sim's own reader), the one binding of sat-ecu-sim and of the tests. Signals are raw
integers in DBC order.

find_library() applies one rule, the first that exists (as verify/clib.py for libsat_py.so):
1. the path given (sat-ecu-sim --lib), then $EPS_PY_LIB when set (a missing file there is an
   error, not a reason to look elsewhere);
2. the copy inside the installed package (`pip install ./host_tools` from a checkout compiles
   firmware/py/eps_py.c, the core, its fake port and lib/ into it: host_tools/setup.py);
3. build/host/firmware/libeps_py.so of the checkout the package runs from (an editable
   install; built by `cmake --preset host && cmake --build --preset host`);
else LibraryNotFound, one line saying how to get it.
"""
from __future__ import annotations

import ctypes
import functools
import os
import pathlib

from .. import resources
from ..spec.can import database

ENV_VAR = "EPS_PY_LIB"
BUILD_REL = "build/host/firmware/libeps_py.so"  # in the checkout (editable install)

FLAG_EXT, FLAG_RTR, FLAG_FD = 0x01, 0x02, 0x04
SEED_BYTES = 16  # EPS_XCP_SEED_BYTES
PARAM_SLOTS = 16  # EPS_PARAM_SLOTS
# eps_py_key_check_t: (resource, seed, key, key_len) -> 1 when the key is right
KEY_CHECK = ctypes.CFUNCTYPE(ctypes.c_int32, ctypes.c_uint32, ctypes.POINTER(ctypes.c_uint8),
                             ctypes.POINTER(ctypes.c_uint8), ctypes.c_uint32)
# eps_py_sim_stats' order (eps_stats_t's names)
STATS = ("ticks", "cmds_answered", "acks_answered", "status_sent", "e2e_errors", "overload_drops",
         "lost_frames", "overruns", "max_exec_us", "rx_errors", "tx_full", "tx_errors",
         "clock_faults", "activations", "grips_answered", "grip_restarts")
MSG_BYTES = 512  # EPS_SIM_TOML_MSG_BYTES: the reader's messages


LibraryNotFound = resources.LibraryNotFound


@functools.cache
def signals() -> dict[int, list[str]]:
    """Signal names per identifier, in the order of eps_py_pack / eps_py_unpack: the DBC's (the
    generated codec's struct order), read from the DBC when first asked for."""
    return {m.frame_id: [s.name for s in m.signals] for m in database().messages}


def find_library(path: str | os.PathLike | None = None) -> pathlib.Path:
    """libeps_py.so by the rule of the module's docstring (resources.find_library)."""
    return resources.find_library(resources.EPS_LIBRARY_NAME, ENV_VAR, BUILD_REL,
                                  "firmware/py/eps_py.c", "the firmware core", path)


class SimConfig(ctypes.Structure):
    """eps_py_sim_config_t: the loop's configuration as eps-sim's options set it."""

    _fields_ = [(name, ctypes.c_uint32) for name in (
        "period_us", "timeout_us", "max_per_tick", "ramp_Nm_per_s", "track_Nm_per_s",
        "torque_limit_mNm", "measured_slots", "xcp", "xcp_cmd_id", "xcp_res_id",
        "background_activation")]


class TireSet(ctypes.Structure):
    """sat_params_t: a tire's parameter set in lib/'s integer units (eps-sim's --tire)."""

    _fields_ = [(name, ctypes.c_int32) for name in (
        "c_theta_mNm_per_deg", "theta_a_mdeg", "theta_b_mdeg", "k_t_e4", "contact_len_e4_m",
        "phi_e4", "r_n_N", "load_exp_theta_e4", "load_exp_c_theta_e4", "relax_len_mm")]


class GripConfig(ctypes.Structure):
    """sat_grip_config_t: the vehicle and the estimator's settings (eps-sim's --vehicle)."""

    _fields_ = [(name, ctypes.c_int32) for name in (
        "mass_kg", "cog_to_front_mm", "cog_to_rear_mm", "yaw_inertia_kg_m2", "track_mm",
        "cog_height_mm", "rear_stiffness_N_per_rad", "warn_grip_used_e3", "conf_deficit_lo_e3",
        "conf_deficit_hi_e3")]


class EpsLib:
    """libeps_py.so loaded: path (default: find_library())."""

    def __init__(self, path: str | os.PathLike | None = None):
        self.path = find_library(path)
        try:
            self._lib = lib = ctypes.CDLL(str(self.path))
        except OSError as exc:
            raise LibraryNotFound(f"{self.path}: not a loadable libeps_py.so ({exc})") from None
        u8p = ctypes.POINTER(ctypes.c_uint8)
        i64p = ctypes.POINTER(ctypes.c_int64)
        u32, i32, vp = ctypes.c_uint32, ctypes.c_int32, ctypes.c_void_p
        cfgp = ctypes.POINTER(SimConfig)
        tirep, gripp = ctypes.POINTER(TireSet), ctypes.POINTER(GripConfig)
        sigs = {
            "eps_py_protect": ([u8p, u32], None),
            "eps_py_crc_check": ([u8p, u32], i32),
            "eps_py_pack": ([u32, i64p, u8p], i32),
            "eps_py_unpack": ([u32, u8p, i64p], i32),
            "eps_py_trunc_mNm_to_dNm": ([i32], i32),
            "eps_py_sim_size": ([], u32),
            "eps_py_sim_config_size": ([], u32),
            "eps_py_sim_config_default": ([cfgp], None),
            "eps_py_sim_start": ([vp, cfgp, KEY_CHECK], i32),
            "eps_py_sim_init": ([vp, u32, u32, u32, u32, KEY_CHECK], i32),
            "eps_py_sim_set_calibration_allowed": ([vp, i32], None),
            "eps_py_sim_push": ([vp, u32, u32, u32, u8p], i32),
            "eps_py_sim_set_time": ([vp, u32], None),
            "eps_py_sim_tick": ([vp], None),
            "eps_py_sim_tx_count": ([vp], u32),
            "eps_py_sim_tx_get": ([vp, u32, ctypes.POINTER(u32), u8p], i32),
            "eps_py_sim_clear_tx": ([vp], None),
            "eps_py_sim_state": ([vp], i32),
            "eps_py_sim_torque": ([vp, ctypes.POINTER(i32), ctypes.POINTER(i32)], None),
            "eps_py_sim_stats": ([vp, ctypes.POINTER(u32), u32], u32),
            "eps_py_params_size": ([], u32),
            "eps_py_grip_config_size": ([], u32),
            "eps_py_read_tire": ([ctypes.c_char_p, tirep, ctypes.c_char_p, u32], i32),
            "eps_py_read_vehicle": ([ctypes.c_char_p, gripp, ctypes.c_char_p, u32], i32),
            "eps_py_sim_set_grip": ([vp, tirep, gripp], i32),
        }
        try:
            for name, (args, res) in sigs.items():
                fn = getattr(lib, name)
                fn.argtypes = args
                fn.restype = res
        except AttributeError as exc:
            raise LibraryNotFound(f"{self.path}: not this version's libeps_py.so ({exc}): "
                                  "rebuild it") from None
        for name, size, struct in (("eps_py_sim_config_t", lib.eps_py_sim_config_size(), SimConfig),
                                   ("sat_params_t", lib.eps_py_params_size(), TireSet),
                                   ("sat_grip_config_t", lib.eps_py_grip_config_size(),
                                    GripConfig)):
            if size != ctypes.sizeof(struct):
                raise LibraryNotFound(f"{self.path}: {name} has {size} bytes, the binding "
                                      f"{ctypes.sizeof(struct)}: rebuild it")

    @staticmethod
    def _buf(data: bytes) -> ctypes.Array:
        if len(data) != 8:
            raise ValueError("frames of this protocol have 8 bytes")
        return (ctypes.c_uint8 * 8)(*data)

    def protect(self, data: bytes, data_id: int) -> bytes:
        """byte 0 := the Profile 1 CRC of the rest (counter untouched)."""
        b = self._buf(data)
        self._lib.eps_py_protect(b, data_id)
        return bytes(b)

    def crc_ok(self, data: bytes, data_id: int) -> bool:
        """eps_e2e_p01_crc_check: its result 0 (EPS_OK) means the CRC is right."""
        return self._lib.eps_py_crc_check(self._buf(data), data_id) == 0

    def pack(self, frame_id: int, values: dict[str, int]) -> bytes:
        names = signals()[frame_id]
        arr = (ctypes.c_int64 * len(names))(*[int(values[n]) for n in names])
        out = (ctypes.c_uint8 * 8)()
        if self._lib.eps_py_pack(frame_id, arr, out) != 0:
            raise ValueError(f"unknown frame id {frame_id:#x}")
        return bytes(out)

    def unpack(self, frame_id: int, data: bytes) -> dict[str, int]:
        names = signals()[frame_id]
        arr = (ctypes.c_int64 * len(names))()
        if self._lib.eps_py_unpack(frame_id, self._buf(data), arr) != len(names):
            raise ValueError(f"unknown frame id {frame_id:#x}")
        return dict(zip(names, arr, strict=False))

    def trunc_mNm_to_dNm(self, trunc_mNm: int) -> int:
        return self._lib.eps_py_trunc_mNm_to_dNm(trunc_mNm)

    def _read(self, fn, path: str | os.PathLike, struct):
        out = struct()
        msg = ctypes.create_string_buffer(MSG_BYTES)
        if fn(os.fsencode(path), ctypes.byref(out), msg, MSG_BYTES) != 0:
            raise ValueError(msg.value.decode("utf-8", "replace"))
        return out

    def read_tire(self, path: str | os.PathLike) -> TireSet:
        """eps-sim's --tire FILE: ValueError with the reader's one line "<path>: <key>: <why>"."""
        return self._read(self._lib.eps_py_read_tire, path, TireSet)

    def read_vehicle(self, path: str | os.PathLike) -> GripConfig:
        """eps-sim's --vehicle FILE, as read_tire()."""
        return self._read(self._lib.eps_py_read_vehicle, path, GripConfig)

    def default_config(self) -> SimConfig:
        """eps_loop_config_default's values, an XCP slave on its default identifiers."""
        cfg = SimConfig()
        self._lib.eps_py_sim_config_default(ctypes.byref(cfg))
        return cfg

    def sim(self, config: SimConfig | None = None, key_check=None, **values) -> Sim:
        """A new loop: config (default: default_config()) with the fields of values changed."""
        return Sim(self, config, key_check, **values)


class Sim:
    """One eps_loop_t on the fake port: push frames, set the clock, tick, read what was sent."""

    def __init__(self, eps: EpsLib, config: SimConfig | None = None, key_check=None, **values):
        """key_check(resource, seed: bytes, key: bytes) -> bool: the XCP slave's key check
        (None: none, nothing unlocks). ValueError when eps_loop_init refuses the
        configuration."""
        self._lib = eps._lib
        cfg = eps.default_config() if config is None else SimConfig.from_buffer_copy(config)
        for name, value in values.items():
            if name not in dict(SimConfig._fields_):
                raise TypeError(f"no configuration value {name!r}")
            setattr(cfg, name, value)
        self.config = cfg
        self._mem = ctypes.create_string_buffer(self._lib.eps_py_sim_size() + 16)
        self._p = ctypes.c_void_p((ctypes.addressof(self._mem) + 15) & ~15)

        def check(resource, seed, key, key_len):
            try:
                return 1 if key_check(resource, ctypes.string_at(seed, SEED_BYTES),
                                      ctypes.string_at(key, key_len)) else 0
            except Exception:  # never into C: a failing check is a wrong key
                return 0

        # kept alive as long as the loop that calls it
        self._key_check = KEY_CHECK(check) if key_check is not None else KEY_CHECK()
        rc = self._lib.eps_py_sim_start(self._p, ctypes.byref(cfg), self._key_check)
        if rc != 0:
            raise ValueError(f"eps_loop_init refused the configuration ({rc})")

    def set_grip(self, tire: TireSet | None, vehicle: GripConfig | None = None) -> int:
        """eps_loop_set_grip() on the simulation's estimator: tire and vehicle (as read_tire()
        and read_vehicle() give them), or tire None for none; its result (0 = EPS_OK)."""
        if tire is None:
            return self._lib.eps_py_sim_set_grip(self._p, None, None)
        return self._lib.eps_py_sim_set_grip(self._p, ctypes.byref(tire),
                                             ctypes.byref(vehicle) if vehicle is not None else None)

    def set_calibration_allowed(self, allowed: bool) -> None:
        """The calibration gate (eps_config_t.calibration_allowed) from the next tick on."""
        self._lib.eps_py_sim_set_calibration_allowed(self._p, 1 if allowed else 0)

    def push(self, frame_id: int, data: bytes, flags: int = 0, dlc: int = 8) -> None:
        data = bytes(data).ljust(8, b"\0")[:8]
        # eps_fake_push: 0 (EPS_FAKE_OK) queued, else EPS_FAKE_FULL
        if self._lib.eps_py_sim_push(self._p, frame_id, flags, dlc, EpsLib._buf(data)) != 0:
            raise OverflowError("fake port receive queue full")

    def tick(self, now_us: int) -> list[tuple[int, bytes]]:
        """Sets the clock, runs one tick, returns (and forgets) the frames it sent."""
        self._lib.eps_py_sim_set_time(self._p, now_us & 0xFFFFFFFF)
        self._lib.eps_py_sim_tick(self._p)
        out = []
        for i in range(self._lib.eps_py_sim_tx_count(self._p)):
            fid = ctypes.c_uint32()
            data = (ctypes.c_uint8 * 8)()
            self._lib.eps_py_sim_tx_get(self._p, i, ctypes.byref(fid), data)
            out.append((fid.value, bytes(data)))
        self._lib.eps_py_sim_clear_tx(self._p)
        return out

    @property
    def state(self) -> int:
        return self._lib.eps_py_sim_state(self._p)

    @property
    def steering_torque_mNm(self) -> tuple[int, int]:
        fl, fr = ctypes.c_int32(), ctypes.c_int32()
        self._lib.eps_py_sim_torque(self._p, ctypes.byref(fl), ctypes.byref(fr))
        return fl.value, fr.value

    def stats(self) -> dict[str, int]:
        """The loop's counters (eps_loop_stats), by eps_stats_t's names."""
        out = (ctypes.c_uint32 * len(STATS))()
        self._lib.eps_py_sim_stats(self._p, out, len(STATS))
        return dict(zip(STATS, out, strict=True))
