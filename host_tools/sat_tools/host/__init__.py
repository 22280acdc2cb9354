"""`sat-host`: the CAN host tool, the offline log check, the XCP master (cli.py the entry point)."""
