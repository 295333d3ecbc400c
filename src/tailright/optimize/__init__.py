"""Design optimisation (``tailright optimize``): Optuna studies over the sweep machinery.

``spec`` parses and validates a spec, ``objectives`` evaluates a design over the surfaces,
``study`` runs the stored, resumable study with one or more workers, ``pareto`` marks the
non-dominated designs, ``results`` writes the trial table.
"""
