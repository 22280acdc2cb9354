"""XCP's seed & key as the ECU and the host agree on it (docs/xcp.md, "Protection"): the key of
a seed is the first 16 bytes of HMAC-SHA-256(secret, resource byte || seed), the secret the
bytes of a file with one trailing newline dropped, 1..4096 bytes (eps-sim's eps_sim_key.c and
--xcp-secret; sat-host xcp's master, sat-ecu-sim's key check)."""
from __future__ import annotations

import hashlib
import hmac
import pathlib

KEY_BYTES = 16
SECRET_MAX = 4096  # EPS_SIM_SECRET_MAX


class SecretError(ValueError):
    """A secret file that cannot be used: one line naming the file."""


def read_secret(path) -> bytes:
    """The secret of --xcp-secret FILE: its bytes, one trailing newline dropped. SecretError
    (one line) when it cannot be read or is empty or too long."""
    try:
        data = pathlib.Path(path).read_bytes()
    except OSError as exc:
        raise SecretError(f"cannot read --xcp-secret file {path}: {exc.strerror or exc}") from None
    if data.endswith(b"\n"):
        data = data[:-1]
    if not 1 <= len(data) <= SECRET_MAX:
        raise SecretError(f"bad --xcp-secret file {path}: the secret must be 1..{SECRET_MAX} "
                          "bytes (one trailing newline not counted)")
    return data


def key_of(secret: bytes, resource: int, seed: bytes) -> bytes:
    """The key of seed for resource: the first 16 bytes of HMAC-SHA-256(secret, resource byte
    || seed)."""
    return hmac.new(secret, bytes([resource]) + bytes(seed), hashlib.sha256).digest()[:KEY_BYTES]


def key_check_of(secret: bytes):
    """The ECU's check of UNLOCK's key for secret: (resource, seed, key) -> bool, in constant
    time."""
    def check(resource: int, seed: bytes, key: bytes) -> bool:
        return hmac.compare_digest(bytes(key), key_of(secret, resource, seed))
    return check
