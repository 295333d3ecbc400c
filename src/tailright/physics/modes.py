"""Contact modes of the hybrid system.

Each contact (the shell, the tail tip and, in the physical maneuver, the two leg tips) is in one
of four states:

* ``STICK`` -- on the ground without slip (for the shell: rolling without slip, eq. 5);
* ``SLIDE_POS`` / ``SLIDE_NEG`` -- on the ground, slipping in +E1 / -E1 with
  Coulomb friction ``-mu N sign(slip)`` (eq. 20);
* ``OFF`` -- off the ground.

A :class:`Mode` is the pair. The choice of mode at a switch lives in
:func:`tailright.physics.kernels.select_mode`; the equations of each mode in
:func:`tailright.physics.kernels.solve_mode`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from tailright.physics.layout import CONTACT_STATES as _DECLARED

_CODES = dict(_DECLARED)
STICK, SLIDE_POS, SLIDE_NEG, OFF = _CODES["stick"], _CODES["slide_pos"], _CODES["slide_neg"], _CODES["off"]
"""The contact-state codes, as declared once in :data:`tailright.physics.layout.CONTACT_STATES`."""

CONTACT_STATES = tuple(code for _, code in _DECLARED)

_BODY_NAMES = {STICK: "roll", SLIDE_POS: "slip+", SLIDE_NEG: "slip-", OFF: "off"}
_TAIL_NAMES = {STICK: "stick", SLIDE_POS: "slip+", SLIDE_NEG: "slip-", OFF: "off"}


@dataclass(frozen=True)
class Mode:
    """Contact state of the shell (``body``), of the tail tip (``tail``) and of the two leg tips
    (``leg_minus`` at body point (-leg_span/2, leg_height), ``leg_plus`` at (+leg_span/2, leg_height);
    off the ground unless the physical maneuver lands on them)."""

    body: int
    tail: int
    leg_minus: int = OFF
    leg_plus: int = OFF

    @property
    def label(self) -> str:
        """Readable label, e.g. ``shell slip+ / tail slip-``; legs appear when one is on the ground
        (``shell off / tail stick / leg- stick``)."""
        text = f"shell {_BODY_NAMES[self.body]} / tail {_TAIL_NAMES[self.tail]}"
        if self.leg_minus != OFF or self.leg_plus != OFF:
            text += f" / leg- {_TAIL_NAMES[self.leg_minus]} / leg+ {_TAIL_NAMES[self.leg_plus]}"
        return text

    @property
    def locked(self) -> bool:
        """Both contacts stick: four constraints on four coordinates, no motion possible."""
        return self.body == STICK and self.tail == STICK

    @property
    def airborne(self) -> bool:
        """Neither contact touches the ground."""
        return self.body == OFF and self.tail == OFF

    def __str__(self) -> str:
        return self.label


ALL_MODES = tuple(Mode(b, t) for b in CONTACT_STATES for t in CONTACT_STATES)


def slip_directions(modes: Iterable[Mode]) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """The successive sliding directions of the shell and of the tail over a sequence of modes.

    Each is the sequence of ``SLIDE_POS``/``SLIDE_NEG`` states in the order they occur, with
    repeats collapsed: ``(1,)`` for a shell that only slips in +E1.
    """
    body: list[int] = []
    tail: list[int] = []
    for mode in modes:
        for dirs, state in ((body, mode.body), (tail, mode.tail)):
            if state in (SLIDE_POS, SLIDE_NEG) and (not dirs or dirs[-1] != state):
                dirs.append(state)
    return tuple(body), tuple(tail)
