"""PDDL output: names (a two-way map) and the writer."""
