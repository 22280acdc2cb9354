"""Host tools of the SAT ECU library: the double reference, generators and checks."""
