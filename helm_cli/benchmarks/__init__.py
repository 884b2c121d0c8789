"""The paper's evaluation as a reproducible benchmark: suites, runner, table, CSV/JSON and plot."""
