"""The models a sweep can run: one registry entry per model, one function per model.

Every model is a :class:`~tailright.sweep.models.model.Model` in :data:`MODELS`. Its ``evaluate(robot,
surface, options)`` takes the profiles of one point (SI dataclasses) and the model's resolved options (SI
values, see :attr:`~tailright.sweep.models.model.Model.options`) and returns one row: a flat dict of
JSON-compatible values named as in the model's JSON output (``righting_time_ms``, ``required_torque_mNm``).
Adding a model is one module here (its functions and its :class:`~tailright.sweep.models.model.Model`:
:mod:`~tailright.sweep.models.terrestrial`, :mod:`~tailright.sweep.models.quasi_static`,
:mod:`~tailright.sweep.models.aerial`) and one entry in :data:`MODELS`; the sweep machinery never branches
on the model name.

``version`` is part of every point id (:meth:`tailright.sweep.spec.SweepSpec.point_id`): bump it when
a model's results change, so that checkpoints and committed tables made by the old model
are not mistaken for the new one's.

``evaluate_batch`` runs a list of points and returns their outputs by column (one list or numpy
array per output, :data:`tailright.io.Column`); without a ``batch`` function of its own
a model's rows are turned into columns. The terrestrial model's batch runs the compiled solver
once per chunk and builds its columns straight from the result vectors and event logs.
"""

from __future__ import annotations

from tailright.errors import TailrightInputError
from tailright.sweep.models import aerial, quasi_static, terrestrial, three_d
from tailright.sweep.models.model import Model

MODELS: dict[str, Model] = {
    model.name: model for model in (terrestrial.MODEL, quasi_static.MODEL, aerial.MODEL, three_d.MODEL)
}
"""Model name (the spec's ``model:``) -> :class:`~tailright.sweep.models.model.Model`."""


def get_model(name: str, *, source: str | None = None) -> Model:
    """The registered model ``name``; an unknown name is a one-line input error."""
    if name not in MODELS:
        import difflib

        close = difflib.get_close_matches(str(name), MODELS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise TailrightInputError(
            f"unknown model {name!r}{hint}; known models: {', '.join(MODELS)}", source=source, key="model"
        )
    return MODELS[name]


__all__ = ["MODELS", "get_model"]
