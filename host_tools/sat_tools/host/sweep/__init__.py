"""`sat-host sweep`: its plan, acceptance rule, engine, report and plots."""
