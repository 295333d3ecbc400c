"""The code generated from the layout (:mod:`tailright.physics.layout`) into the compiled modules.

numba freezes module globals when it compiles and its on-disk cache only watches the file a function is
defined in. So the layout's integer constants are written *into* :mod:`tailright.physics.kernels.constants`
as literals, and every compiled module that calls into another carries the digest of the sources it depends
on (:data:`DEPENDENCIES`): editing a kernel changes the digest block of its callers, and numba recompiles
them. ``python -m tailright.physics.codegen`` rewrites the stale blocks; ``tests/physics/test_layout.py``
fails when one is stale.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

from tailright.physics.layout import (
    CONTACT_KINDS,
    CONTACT_ROW,
    CONTACT_STATES,
    CONTACTS,
    DRIVE_SOLUTION,
    DRIVE_STATE,
    EVENT_LOG,
    EVENT_SLOTS_PER_CONTACT,
    FLIGHT_MODELS,
    GLOBAL_EVENTS,
    HYBRID,
    KINEMATICS,
    LABELS,
    OPTIONS,
    OUTCOMES,
    PARAMETERS,
    REASONS,
    RESULTS,
    STATS,
    TERRAIN_MODES,
    UNTIL,
    workspace_offsets,
)
from tailright.profiles.schema import CONTROLLER_KINDS


def _constant(prefix: str, name: str) -> str:
    return prefix + re.sub(r"[^A-Za-z0-9]+", "_", name).upper().strip("_")


def generated_constants() -> str:
    """The literal constants of :mod:`tailright.physics.kernels` (the generated block's body)."""
    lines: list[str] = []

    def block(title: str, prefix: str, names: tuple[str, ...], count: str) -> None:
        lines.append(f"# {title}")
        for i, name in enumerate(names):
            lines.append(f"{_constant(prefix, name)} = {i}")
        lines.append(f"{count} = {len(names)}")

    block("parameter vector (layout.Parameters)", "P_", PARAMETERS, "N_PARAMETERS")
    lines.append("# the rough ground's random Fourier features after the parameters (layout.TERRAIN_MODES)")
    lines.append(f"N_TERRAIN_MODES = {TERRAIN_MODES}")
    lines.append(f"P_TERRAIN_WAVENUMBERS = {len(PARAMETERS)}")
    lines.append(f"P_TERRAIN_PHASES = {len(PARAMETERS) + TERRAIN_MODES}")
    lines.append(f"N_PARAMETER_VECTOR = {len(PARAMETERS) + 2 * TERRAIN_MODES}")
    block("option vector (layout.OPTIONS)", "O_", OPTIONS, "N_OPTIONS")
    lines.append("# flight models (layout.FLIGHT_MODELS)")
    for i, name in enumerate(FLIGHT_MODELS):
        lines.append(f"{_constant('FLIGHT_', name)} = {i}")
    lines.append("# where the physical maneuver stops (layout.UNTIL)")
    for i, name in enumerate(UNTIL):
        lines.append(f"{_constant('UNTIL_', name)} = {i}")
    lines.append("# outcome codes (layout.OUTCOMES)")
    for i, outcome in enumerate(OUTCOMES):
        lines.append(f"{_constant('OUTCOME_', outcome or 'none')} = {i}")
    block("result vector (layout.RESULTS)", "R_", RESULTS, "N_RESULTS")
    lines.append("# reason codes (layout.REASONS)")
    for i, reason in enumerate(REASONS):
        lines.append(f"{_constant('REASON_', reason or 'none')} = {i}")
    lines.append("# special event-log labels (layout.LABELS)")
    for i, label in enumerate(LABELS):
        lines.append(f"{_constant('LABEL_', label.split(' ')[0])} = {-(i + 1)}")
    lines.append("# contact states (layout.CONTACT_STATES)")
    for name, code in CONTACT_STATES:
        lines.append(f"{name.upper()} = {code}")
    lines.append("# contact geometry kinds (layout.CONTACT_KINDS)")
    for i, kind in enumerate(CONTACT_KINDS):
        lines.append(f"{_constant('KIND_', kind)} = {i}")
    block("contact table row (layout.CONTACT_ROW)", "C_", CONTACT_ROW, "N_CONTACT_ROW")
    block("contact kinematics row (layout.KINEMATICS)", "KIN_", KINEMATICS, "N_KINEMATICS")
    block("hybrid supervisor state (layout.HYBRID)", "H_", HYBRID, "N_HYBRID")
    block("force statistics (layout.STATS)", "ST_", STATS, "N_STATS")
    block("event log row (layout.EVENT_LOG)", "E_", EVENT_LOG, "N_EVENT_LOG")
    lines.append("# contacts (layout.CONTACTS)")
    for i, (name, _, _) in enumerate(CONTACTS):
        lines.append(f"{_constant('CONTACT_', name)} = {i}")
    lines.append(f"N_CONTACTS = {len(CONTACTS)}")
    lines.append("# state: q (4), q_dot (4), motor work, friction work per contact, the drive's (layout.DRIVE_STATE)")
    lines.append("N_Q = 4")
    lines.append("Z_RATES = 4")
    lines.append("Z_MOTOR_WORK = 8")
    lines.append("Z_FRICTION_WORK = 9")
    n_mechanical = 8 + 1 + len(CONTACTS)
    lines.append(f"N_STATE_MECHANICAL = {n_mechanical}")
    for i, name in enumerate(DRIVE_STATE):
        lines.append(f"{_constant('Z_', name)} = {n_mechanical + i}")
    lines.append(f"N_STATE = {n_mechanical + len(DRIVE_STATE)}")
    lines.append("# mode solution: q_ddot (4), (F.E1, F.E2) per contact, motor torque, the drive's (DRIVE_SOLUTION)")
    lines.append("S_FORCE_T = 4")
    lines.append("S_FORCE_N = 5")
    lines.append(f"S_TORQUE = {4 + 2 * len(CONTACTS)}")
    for i, name in enumerate(DRIVE_SOLUTION):
        lines.append(f"{_constant('S_', name)} = {4 + 2 * len(CONTACTS) + 1 + i}")
    lines.append(f"N_SOLUTION = {4 + 2 * len(CONTACTS) + 1 + len(DRIVE_SOLUTION)}")
    lines.append("# controller codes (profiles.schema.CONTROLLER_KINDS)")
    for i, name in enumerate(CONTROLLER_KINDS):
        lines.append(f"{_constant('CONTROL_', name)} = {i}")
    lines.append("# unknowns of a mode: q_ddot, two per contact, the lock's internal torque")
    lines.append(f"N_UNKNOWNS = {4 + 2 * len(CONTACTS) + 1}")
    lines.append("# event slots (layout.EVENT_SLOTS_PER_CONTACT, layout.GLOBAL_EVENTS)")
    lines.append(f"EVENT_SLOTS_PER_CONTACT = {EVENT_SLOTS_PER_CONTACT}")
    n_contact_slots = EVENT_SLOTS_PER_CONTACT * len(CONTACTS)
    for i, name in enumerate(GLOBAL_EVENTS):
        lines.append(f"{_constant('EV_', name)} = {n_contact_slots + i}")
    lines.append(f"N_EVENTS = {n_contact_slots + len(GLOBAL_EVENTS)}")
    lines.append(f"N_MODES = {len(CONTACT_STATES) ** len(CONTACTS)}")
    lines.append("# the integrator's workspace (layout.WORKSPACE): offsets into one flat buffer")
    offsets, total = workspace_offsets()
    for name, offset in offsets.items():
        lines.append(f"{_constant('W_', name)} = {offset}")
    lines.append(f"N_WORKSPACE = {total}")
    return "\n".join(lines) + "\n"


_PHYSICS = Path(__file__).resolve().parent
BEGIN = "# --- BEGIN GENERATED by tailright.physics.codegen (python -m tailright.physics.codegen); do not edit"
END = "# --- END GENERATED"

DEPENDENCIES: dict[str, tuple[str, ...]] = {
    "kernels/constants.py": (),
    "kernels/borrow.py": ("kernels/constants.py",),
    "kernels/shell.py": ("kernels/constants.py",),
    "kernels/points.py": ("kernels/constants.py", "kernels/shell.py"),
    "kernels/terrain.py": ("kernels/constants.py", "kernels/points.py"),
    "kernels/drive.py": ("kernels/constants.py",),
    "kernels/contacts.py": ("kernels/constants.py", "kernels/terrain.py", "kernels/drive.py"),
    "kernels/dynamics.py": ("kernels/contacts.py", "kernels/drive.py"),
    "kernels/consistency.py": ("kernels/dynamics.py",),
    "kernels/events.py": ("kernels/consistency.py",),
    "integrate.py": ("kernels/events.py", "kernels/borrow.py"),
    "impact.py": ("kernels/dynamics.py",),
    "hybrid/state.py": ("kernels/events.py", "kernels/borrow.py"),
    "hybrid/decision.py": ("hybrid/state.py", "outcome.py"),
    "hybrid/jumps.py": ("hybrid/decision.py", "impact.py"),
    "hybrid/control.py": ("hybrid/jumps.py",),
    "hybrid/result.py": ("hybrid/control.py",),
    "hybrid/supervisor.py": ("hybrid/result.py", "integrate.py"),
}
"""Compiled modules and the compiled modules they call directly (numba's cache only watches a function's own
file). Each generated digest covers the files listed, whose own digest blocks cover theirs, so a change
anywhere below a module changes its digest: write the modules in this (dependency) order."""


def _digest(files: tuple[str, ...]) -> str:
    sha = hashlib.sha256()
    for name in files:
        sha.update((_PHYSICS / name).read_bytes())
    return sha.hexdigest()[:16]


def expected_block(module: str) -> str:
    """The generated block ``module`` must contain (kernels: the constants; callers: a digest)."""
    if module == "kernels/constants.py":
        body = generated_constants()
    else:
        deps = DEPENDENCIES[module]
        body = (
            f"# digest of {', '.join(deps)}\n"
            "# (a change there changes this file, so numba recompiles it)\n"
            f'DEPENDENCY_DIGEST = "{_digest(deps)}"\n'
        )
    return f"{BEGIN}\n{body}{END}\n"


def current_block(module: str) -> str:
    """The generated block as it stands in ``module``."""
    text = (_PHYSICS / module).read_text()
    start, end = text.index(BEGIN), text.index(END)
    return text[start : end + len(END)] + "\n"


def write_blocks() -> list[str]:
    """Rewrite every stale generated block, in dependency order; returns the modules changed."""
    changed = []
    for module in DEPENDENCIES:
        path = _PHYSICS / module
        text = path.read_text()
        start, end = text.index(BEGIN), text.index(END) + len(END) + 1
        new = text[:start] + expected_block(module) + text[end:]
        if new != text:
            path.write_text(new)
            changed.append(module)
    return changed


if __name__ == "__main__":  # pragma: no cover
    print("rewrote:", ", ".join(write_blocks()) or "nothing (all blocks current)")
