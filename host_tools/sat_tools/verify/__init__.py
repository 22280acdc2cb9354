"""`sat-compare` (cli.py), the C library's ctypes binding, the paper's claims and figures."""
