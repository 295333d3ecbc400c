"""The command line's copies of the solver's declarations, which it cannot import (``import tailright.cli``
stays free of numpy, and the physics brings it): they must agree with the solver's own."""

from __future__ import annotations

import inspect
import math

from tailright.cli.common import parse_option_quantity
from tailright.cli.maneuver_options import Flight, parse_initial_slip
from tailright.cli.simulate import DEFAULT_FLIGHT, simulate
from tailright.design.motor_size import SizingOptions
from tailright.physics.layout import FLIGHT_MODELS
from tailright.physics.options import SimulationOptions


def test_the_flight_choices_are_the_solvers_flight_models_in_order() -> None:
    assert tuple(Flight) == FLIGHT_MODELS, (tuple(Flight), FLIGHT_MODELS)


def test_simulate_defaults_are_the_simulation_options_defaults() -> None:
    defaults = SimulationOptions()
    parameters = inspect.signature(simulate).parameters
    assert parameters["flight"].default is None  # the planar model's DEFAULT_FLIGHT, physical with --model 3d
    assert DEFAULT_FLIGHT.value == defaults.flight
    assert parse_initial_slip(parameters["initial_slip"].default) == defaults.initial_slip
    assert parse_option_quantity(parameters["max_time"].default, "time", "--max-time", unit="s") == defaults.max_time
    # written in --help as [default: 180 deg] (the parameter's default is None: the solver's own applies)
    assert math.degrees(defaults.swing_angle) == 180.0


def test_sizing_options_take_the_solvers_defaults() -> None:
    defaults, sizing = SimulationOptions(), SizingOptions()
    assert (sizing.solver, sizing.max_time) == (defaults.solver, defaults.max_time)
