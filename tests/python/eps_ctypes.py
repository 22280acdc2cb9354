"""ctypes binding of libeps_py.so: the firmware core's E2E, codec and loop (fake port).

The library is found at $EPS_PY_LIB, else build/host/firmware/libeps_py.so of the checkout
(built by `cmake --build --preset host`). Signals are raw integers in DBC order.
"""
from __future__ import annotations

import ctypes
import os
import pathlib

from sat_tools.spec.can import database

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_PATH = REPO_ROOT / "build" / "host" / "firmware" / "libeps_py.so"

# signal names per identifier, in the order of eps_py_pack / eps_py_unpack: the DBC's (the
# generated codec's struct order), read from the DBC
SIGNALS = {m.frame_id: [s.name for s in m.signals] for m in database().messages}

FLAG_EXT, FLAG_RTR, FLAG_FD = 0x01, 0x02, 0x04
SEED_BYTES = 16  # EPS_XCP_SEED_BYTES
# eps_py_key_check_t: (resource, seed, key, key_len) -> 1 when the key is right
KEY_CHECK = ctypes.CFUNCTYPE(ctypes.c_int32, ctypes.c_uint32, ctypes.POINTER(ctypes.c_uint8),
                             ctypes.POINTER(ctypes.c_uint8), ctypes.c_uint32)


class EpsLib:
    def __init__(self, path: str | os.PathLike | None = None):
        path = pathlib.Path(path or os.environ.get("EPS_PY_LIB", DEFAULT_PATH))
        if not path.exists():
            raise FileNotFoundError(f"{path} not found: build it with `cmake --build --preset host`")
        self.path = path
        self._lib = lib = ctypes.CDLL(str(path))
        u8p = ctypes.POINTER(ctypes.c_uint8)
        i64p = ctypes.POINTER(ctypes.c_int64)
        u32, i32, vp = ctypes.c_uint32, ctypes.c_int32, ctypes.c_void_p
        sigs = {
            "eps_py_protect": ([u8p, u32], None),
            "eps_py_crc_check": ([u8p, u32], i32),
            "eps_py_pack": ([u32, i64p, u8p], i32),
            "eps_py_unpack": ([u32, u8p, i64p], i32),
            "eps_py_trunc_mNm_to_dNm": ([i32], i32),
            "eps_py_sim_size": ([], u32),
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
        }
        for name, (args, res) in sigs.items():
            fn = getattr(lib, name)
            fn.argtypes = args
            fn.restype = res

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

    def pack(self, frame_id: int, signals: dict[str, int]) -> bytes:
        names = SIGNALS[frame_id]
        arr = (ctypes.c_int64 * len(names))(*[int(signals[n]) for n in names])
        out = (ctypes.c_uint8 * 8)()
        if self._lib.eps_py_pack(frame_id, arr, out) != 0:
            raise ValueError(f"unknown frame id {frame_id:#x}")
        return bytes(out)

    def unpack(self, frame_id: int, data: bytes) -> dict[str, int]:
        names = SIGNALS[frame_id]
        arr = (ctypes.c_int64 * len(names))()
        if self._lib.eps_py_unpack(frame_id, self._buf(data), arr) != len(names):
            raise ValueError(f"unknown frame id {frame_id:#x}")
        return dict(zip(names, arr, strict=False))

    def trunc_mNm_to_dNm(self, trunc_mNm: int) -> int:
        return self._lib.eps_py_trunc_mNm_to_dNm(trunc_mNm)

    def sim(self, **kw) -> Sim:
        return Sim(self, **kw)


class Sim:
    """One eps_loop_t on the fake port: push frames, set the clock, tick, read what was sent."""

    def __init__(self, eps: EpsLib, period_us=1000, timeout_us=20000, max_per_tick=16,
                 ramp_Nm_per_s=1000, key_check=None):
        """key_check(resource, seed: bytes, key: bytes) -> bool: the XCP slave's key check
        (None: none, nothing unlocks)."""
        self._lib = eps._lib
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
        rc = self._lib.eps_py_sim_init(self._p, period_us, timeout_us, max_per_tick, ramp_Nm_per_s,
                                       self._key_check)
        if rc != 0:
            raise ValueError(f"eps_loop_init refused the configuration ({rc})")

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
