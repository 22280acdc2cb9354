"""ctypes binding of libsat_py.so: lib/ built as a shared library with batch entry points.

The library is found at $SAT_PY_LIB, else build/host/host_tools/libsat_py.so of the checkout
(built by `cmake --build --preset host`).
"""
from __future__ import annotations

import ctypes
import os
import pathlib

import numpy as np

from .params import PARAMS, Status, TireParams

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_PATH = REPO_ROOT / "build" / "host" / "host_tools" / "libsat_py.so"


class CParams(ctypes.Structure):
    """sat_params_t."""

    _fields_ = [(s.field, ctypes.c_int32) for s in PARAMS]

    @classmethod
    def of(cls, p: TireParams) -> "CParams":
        return cls(*p.values())


class SatLib:
    """The C library: validation, estimators and model sweeps, with numpy outputs."""

    def __init__(self, path: str | os.PathLike | None = None):
        path = pathlib.Path(path or os.environ.get("SAT_PY_LIB", DEFAULT_PATH))
        if not path.exists():
            raise FileNotFoundError(f"{path} not found: build it with `cmake --build --preset host`")
        self.path = path
        self._lib = lib = ctypes.CDLL(str(path))
        i32, i64p = ctypes.c_int32, ctypes.POINTER(ctypes.c_int64)
        pp = ctypes.POINTER(CParams)
        lib.sat_params_validate.argtypes = [pp]
        lib.sat_params_validate.restype = ctypes.c_int
        lib.sat_param_check.argtypes = [i32, i32]
        lib.sat_param_check.restype = ctypes.c_int
        lib.sat_py_analytic_sweep.argtypes = [pp, i32, i32, ctypes.c_void_p, ctypes.c_void_p]
        lib.sat_py_analytic_sweep.restype = i32
        for name, n in (("sat_mtmax_eq1_mNm", 2), ("sat_mtmax_eq6_mNm", 3),
                        ("sat_mtmax_eq11_mNm", 2), ("sat_mtmax_eq12_mNm", 3),
                        ("sat_ks_eq10_mN_per_deg", 2)):
            fn = getattr(lib, name)
            fn.argtypes = [i32] * n + [i64p]
            fn.restype = ctypes.c_int
        self.builtin = [TireParams(*[getattr(b, s.field) for s in PARAMS])
                        for b in (CParams * 2).in_dll(lib, "sat_builtin_params")]

    def validate(self, p: TireParams) -> Status:
        return Status(self._lib.sat_params_validate(ctypes.byref(CParams.of(p))))

    def param_check(self, param_id: int, value: int) -> Status:
        return Status(self._lib.sat_param_check(param_id, value))

    def estimator(self, name: str, *args: int) -> tuple[Status, int]:
        """One of the sat_mtmax_eq*_mNm / sat_ks_eq10_mN_per_deg functions -> (status, value)."""
        out = ctypes.c_int64(0)
        st = getattr(self._lib, name)(*args, ctypes.byref(out))
        return Status(st), out.value

    def analytic_sweep(self, p: TireParams, first_mdeg: int, count: int):
        """Model 0 at first_mdeg .. first_mdeg + count - 1 -> (torque_mNm int32[], flags uint8[])."""
        torque = np.zeros(count, dtype=np.int32)
        flags = np.zeros(count, dtype=np.uint8)
        st = self._lib.sat_py_analytic_sweep(ctypes.byref(CParams.of(p)), first_mdeg, count,
                                             torque.ctypes.data, flags.ctypes.data)
        if st != Status.OK:
            raise ValueError(f"sat_analytic_init: {Status(st).name}")
        return torque, flags
