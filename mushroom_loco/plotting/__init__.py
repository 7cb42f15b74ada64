"""Seed-averaged learning curves, results tables, gait (foot-height) plots and videos, read from the
results folders experiments write (``<config>/<seed>/metrics.csv``)."""

from mushroom_loco.plotting.curves import plot_grid_curves, seed_average
from mushroom_loco.plotting.results import ResultsError, load_results
from mushroom_loco.plotting.table import results_table

__all__ = ["ResultsError", "load_results", "plot_grid_curves", "results_table", "seed_average"]
