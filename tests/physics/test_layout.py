"""The one declaration of the flat layouts, and the constants generated from it into the kernels."""

from __future__ import annotations

import dataclasses
import itertools

import pytest

from tailright.physics import codegen, kernels, layout


@pytest.mark.parametrize("module", list(codegen.DEPENDENCIES))
def test_generated_blocks_are_current(module: str) -> None:
    """numba freezes globals and caches per file: the kernels' constants and the callers' dependency
    digests must be regenerated (``python -m tailright.physics.codegen``) after a change."""
    assert codegen.current_block(module) == codegen.expected_block(module), (
        f"{module}: stale generated block; run `python -m tailright.physics.codegen`"
    )


def test_kernel_constants_follow_the_declarations() -> None:
    for i, name in enumerate(layout.PARAMETERS):
        assert getattr(kernels, "P_" + name.upper()) == i
    for i, name in enumerate(layout.OPTIONS):
        assert getattr(kernels, "O_" + name.upper()) == i
    for i, name in enumerate(layout.RESULTS):
        assert getattr(kernels, "R_" + name.upper()) == i
    for i, reason in enumerate(layout.REASONS):
        assert getattr(kernels, "REASON_" + (reason or "none").upper()) == i
    assert kernels.N_STATE_MECHANICAL == 9 + len(layout.CONTACTS)
    assert kernels.N_STATE == kernels.N_STATE_MECHANICAL + len(layout.DRIVE_STATE)
    for i, name in enumerate(layout.DRIVE_STATE):
        assert getattr(kernels, "Z_" + name.upper()) == kernels.N_STATE_MECHANICAL + i
    for i, name in enumerate(layout.DRIVE_SOLUTION):
        assert getattr(kernels, "S_" + name.upper()) == kernels.S_TORQUE + 1 + i
    assert kernels.N_SOLUTION == kernels.S_TORQUE + 1 + len(layout.DRIVE_SOLUTION)
    assert kernels.N_EVENTS == layout.EVENT_SLOTS_PER_CONTACT * len(layout.CONTACTS) + len(layout.GLOBAL_EVENTS)
    assert [f.name for f in dataclasses.fields(layout.Parameters)] == list(layout.PARAMETERS)


def test_mode_codes_round_trip() -> None:
    states = [code for _, code in layout.CONTACT_STATES]
    for mode in itertools.product(states, repeat=len(layout.CONTACTS)):
        assert layout.mode_states(layout.mode_code(mode)) == mode
    assert len(layout.CONTACTS) == 4 and kernels.N_MODES == 4**4  # shell, tail tip, two leg tips


def test_leg_contacts_are_body_points_with_the_tail_friction() -> None:
    assert layout.CONTACTS[2:] == (("leg_minus", "body_point", "mu_tail"), ("leg_plus", "body_point", "mu_tail"))
    assert layout.event_slot_name(3 * 2, kernels.OFF) == "leg_minus_touchdown"
    assert layout.event_slot_name(kernels.EV_SWING_END, -1) == "swing_end"


def test_event_slot_names() -> None:
    assert layout.event_slot_name(0, kernels.OFF) == "body_touchdown"
    assert layout.event_slot_name(0, kernels.STICK) == "body_normal"
    assert layout.event_slot_name(4, kernels.STICK) == "tail_cone_pos"
    assert layout.event_slot_name(4, kernels.SLIDE_NEG) == "tail_slip_stop"
    assert layout.event_slot_name(kernels.EV_RIGHTED, -1) == "righted"


def test_the_integrators_scratch_names_the_workspace_entries_in_order() -> None:
    from tailright.physics.integrate import Scratch

    assert Scratch._fields == tuple(name for name, _, _ in layout.WORKSPACE)
