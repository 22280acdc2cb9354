"""The lookup tables: the table (table.py), its build from a curve or bench points and its proven bound."""
