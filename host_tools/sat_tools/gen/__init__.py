"""`sat-gen`: the generated C sources and docs, the A2L file (cli.py the entry point)."""
