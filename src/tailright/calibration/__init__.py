"""Calibration: fit a model's unknown parameters to measured trials and telemetry (``tailright calibrate``).

A client of the simulator, like sweeps: the experiments' simulations run through the sweep's batch path,
and nothing here edits a profile (the fit is written to a new file). See :mod:`tailright.calibration.fit`.
"""
