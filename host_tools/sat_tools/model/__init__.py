"""The model: the parameter sets and their catalogue, the double reference of the paper, bench points."""
