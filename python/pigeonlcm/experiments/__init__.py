"""The paper's experiments and parameter studies: the registry of experiments (registry), their
runner (runner) and per-run metrics (run_metrics), the sweep over parameter grids (sweep,
sweep_output), the worker pool both use (tasks), their figures and the results report."""
