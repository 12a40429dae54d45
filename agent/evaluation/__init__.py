"""The evaluation wing: rollouts, results with intervals, the paper's tables, plots and reports."""
