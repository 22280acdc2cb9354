"""`sat-fit`: equations (13)-(14) fitted to bench points (cli.py the entry point)."""
