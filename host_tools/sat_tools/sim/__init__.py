"""`sat-ecu-sim`: the firmware core (libeps_py.so) as an ECU on any python-can bus."""
