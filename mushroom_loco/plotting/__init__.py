"""Seed-averaged learning curves, results tables, gait (foot-height) plots and videos, read from the
results folders experiments write (``<config>/<seed>/metrics.csv``)."""

from mushroom_loco.plotting.curves import plot_grid_curves, plot_panel_curves, seed_average
from mushroom_loco.plotting.results import ResultsError, config_labels, load_results, split_by
from mushroom_loco.plotting.table import (
    first_crossing,
    mean_ci,
    pivot_table,
    results_table,
    threshold_table,
    tracking_report,
)

__all__ = [
    "ResultsError",
    "config_labels",
    "first_crossing",
    "load_results",
    "mean_ci",
    "pivot_table",
    "plot_grid_curves",
    "plot_panel_curves",
    "results_table",
    "seed_average",
    "split_by",
    "threshold_table",
    "tracking_report",
]
