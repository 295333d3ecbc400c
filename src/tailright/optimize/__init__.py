"""Design optimisation (``tailright optimize``): Optuna studies over the sweep machinery.

``spec`` parses and validates a spec (its ``variables``, its ``goals``: objectives and constraints on the
``metrics`` a trial reports, and the ``checks`` of its robots), ``objectives`` evaluates a design over the surfaces,
``study`` runs the stored, resumable study with one or more workers, ``pareto`` marks the
non-dominated designs, ``results`` writes the trial table.
"""
