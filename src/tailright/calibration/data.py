"""Measured data for calibration: righting trials (a CSV or a published summary) and telemetry traces.

Two kinds of measurement, read once at the edge and validated with one-line errors naming the file,
the row (its line number in the file, the header being line 1) and the column:

**Trials** (:func:`read_trials`): a CSV with the columns ``trial, righted, righting_time_ms`` (extra
columns are kept out of the way, not read). ``righted`` is ``true/false`` (also ``yes/no``, ``1/0``); a
righted trial has a positive time, a failed one has none (an empty cell: a failed trial that still has a
time is an error, because nothing can say which time it would be). Or a **summary**
(:func:`trial_summary`), as published tables give it::

    righting_time_ms: {mean: 274, sd: 7.71, n: 10}
    successes: 10/10

**Telemetry** (:func:`read_telemetry`): a CSV with ``trial, t_ms, body_angle_deg`` and optionally
``tail_angle_deg, current_A, voltage_V``, in :meth:`tailright.physics.results.Trajectory.to_pandas`'s
conventions: ``t_ms`` from the swing start (the motor switched on: the zero of the righting time), the body
angle 0 deg inverted and 180 deg on its legs, increasing as it rights. A log with another zero is aligned by
subtracting ``time_zero_ms`` (an experiment key). Time must increase strictly within each trial.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError

TRIAL_COLUMNS: tuple[str, ...] = ("trial", "righted", "righting_time_ms")
TELEMETRY_COLUMNS: tuple[str, ...] = ("trial", "t_ms", "body_angle_deg")
TELEMETRY_OPTIONAL: tuple[str, ...] = ("tail_angle_deg", "current_A", "voltage_V")
_TRUE = ("true", "yes", "1", "y", "t")
_FALSE = ("false", "no", "0", "n", "f")


@dataclass(frozen=True)
class TimeData:
    """The righting outcomes measured in one experiment (times in ms, as measured and published).

    ``times_ms`` are the successful trials' times (empty for a summary); ``mean_ms``/``sd_ms`` their mean
    and sample standard deviation (``None``: no successful trial, or one without a published sd)."""

    trials: int
    successes: int
    times_ms: tuple[float, ...]
    mean_ms: float | None
    sd_ms: float | None
    timed: int
    """How many trials the mean is of (the successful ones)."""
    source: str

    @property
    def per_trial(self) -> bool:
        return bool(self.times_ms)


@dataclass(frozen=True)
class TelemetryTrace:
    """One trial's telemetry, SI: time from the swing start (s) and angles (rad); optional channels ``None``."""

    trial: str
    time: Any
    body_angle: Any
    tail_angle: Any | None = None
    current: Any | None = None
    voltage: Any | None = None


@dataclass(frozen=True)
class Telemetry:
    """The telemetry of one experiment: one trace per trial, in the file's order."""

    source: str
    traces: tuple[TelemetryTrace, ...]

    @property
    def samples(self) -> int:
        return sum(len(t.time) for t in self.traces)


def _read_csv(path: Path, source: str) -> Any:
    import pandas as pd

    if not path.is_file():
        raise TailrightInputError(f"no such file: {path}", source=source)
    try:
        frame = pd.read_csv(path, dtype=str, keep_default_na=False, skipinitialspace=True, comment="#")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise TailrightInputError(f"not a readable CSV file ({' '.join(str(exc).split())})", source=str(path)) from None
    frame.columns = [str(c).strip() for c in frame.columns]
    return frame


def _require_columns(frame: Any, needed: tuple[str, ...], path: Path) -> None:
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise TailrightInputError(
            f"missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)} (expected the columns "
            f"{', '.join(needed)}; found {', '.join(frame.columns) or 'none'})",
            source=str(path),
        )
    if len(frame) == 0:
        raise TailrightInputError("no data rows", source=str(path))


def _number(text: str, path: Path, line: int, column: str, *, allow_empty: bool = False) -> float | None:
    text = text.strip()
    if not text and allow_empty:
        return None
    try:
        value = float(text)
    except ValueError:
        raise TailrightInputError(
            f"expected a number, got {text!r}" if text else "expected a number, got an empty cell",
            source=str(path),
            key=f"row {line}: {column}",
        ) from None
    if not math.isfinite(value):
        raise TailrightInputError(
            f"expected a finite number, got {text!r}", source=str(path), key=f"row {line}: {column}"
        )
    return value


def _rows(frame: Any, path: Path) -> Iterator[tuple[int, dict[str, str], str]]:
    """Each data row: its line number in the file (the header is line 1), its cells by column, its trial."""
    for k, row in enumerate(frame.itertuples(index=False)):
        line = k + 2
        values = dict(zip(frame.columns, row, strict=True))
        trial = str(values["trial"]).strip()
        if not trial:
            raise TailrightInputError(
                "expected a trial name or number, got an empty cell", source=str(path), key=f"row {line}: trial"
            )
        yield line, values, trial


def read_trials(path: Path, *, source: str) -> TimeData:
    """The trial file ``path`` (see the module docstring); ``source`` names the experiment file and key that
    referred to it, for a missing file."""
    frame = _read_csv(path, source)
    _require_columns(frame, TRIAL_COLUMNS, path)
    times: list[float] = []
    successes = 0
    seen: set[str] = set()
    for line, values, trial in _rows(frame, path):
        if trial in seen:
            raise TailrightInputError(f"trial {trial!r} appears twice", source=str(path), key=f"row {line}: trial")
        seen.add(trial)
        flag = str(values["righted"]).strip().lower()
        if flag not in _TRUE + _FALSE:
            raise TailrightInputError(
                f"expected true or false, got {values['righted']!r}", source=str(path), key=f"row {line}: righted"
            )
        righted = flag in _TRUE
        time = _number(str(values["righting_time_ms"]), path, line, "righting_time_ms", allow_empty=True)
        if righted:
            if time is None:
                raise TailrightInputError(
                    "a righted trial needs its righting time (ms)",
                    source=str(path),
                    key=f"row {line}: righting_time_ms",
                )
            if time <= 0:
                raise TailrightInputError(
                    f"expected a positive time (ms), got {time:g}",
                    source=str(path),
                    key=f"row {line}: righting_time_ms",
                )
            successes += 1
            times.append(time)
        elif time is not None:
            raise TailrightInputError(
                f"a trial that did not right has no righting time (got {time:g} ms): leave the cell empty",
                source=str(path),
                key=f"row {line}: righting_time_ms",
            )
    mean = sum(times) / len(times) if times else None
    sd = None
    if len(times) >= 2 and mean is not None:
        sd = math.sqrt(sum((t - mean) ** 2 for t in times) / (len(times) - 1))
    return TimeData(len(frame), successes, tuple(times), mean, sd, len(times), str(path))


def trial_summary(time: Any, successes: Any, *, source: str, key: str) -> TimeData:
    """A published summary: ``righting_time_ms: {mean, sd, n}`` and ``successes: K/N`` (either may be absent,
    not both; ``n`` defaults to the successes)."""
    succeeded, attempted = (None, None) if successes is None else _fraction(successes, source, f"{key}.successes")
    mean = sd = None
    n = succeeded
    if time is not None:
        if not isinstance(time, Mapping):
            raise TailrightInputError(
                f"expected {{mean, sd, n}} (ms), got {time!r}", source=source, key=f"{key}.righting_time_ms"
            )
        unknown = sorted(set(time) - {"mean", "sd", "n"})
        if unknown:
            raise TailrightInputError(
                f"unknown key {unknown[0]!r}; a summary is {{mean, sd, n}}",
                source=source,
                key=f"{key}.righting_time_ms",
            )
        mean = _positive(time.get("mean"), source, f"{key}.righting_time_ms.mean", required=True)
        sd = _positive(time.get("sd"), source, f"{key}.righting_time_ms.sd", required=False)
        if "n" in time:
            n = time["n"]
            if isinstance(n, bool) or not isinstance(n, int) or n < 1:
                raise TailrightInputError(
                    f"expected a whole number >= 1, got {n!r}", source=source, key=f"{key}.righting_time_ms.n"
                )
        if n is None:
            raise TailrightInputError(
                "how many trials the mean is of: give n, or successes: K/N",
                source=source,
                key=f"{key}.righting_time_ms",
            )
        if succeeded is not None and n > succeeded:
            raise TailrightInputError(
                f"a mean of {n} trials but only {succeeded} righted", source=source, key=f"{key}.righting_time_ms.n"
            )
    if attempted is None:
        attempted = succeeded = n or 0
    assert succeeded is not None
    return TimeData(attempted, succeeded, (), mean, sd, n or 0, source)


def _fraction(value: Any, source: str, key: str) -> tuple[int, int]:
    text = str(value).replace(" ", "")
    parts = text.split("/")
    try:
        k, n = (int(p) for p in parts)
    except ValueError:
        raise TailrightInputError(
            f"expected successes as K/N (e.g. 9/10), got {value!r}", source=source, key=key
        ) from None
    if n < 1 or not 0 <= k <= n:
        raise TailrightInputError(
            f"expected successes K/N with 0 <= K <= N, N >= 1, got {value!r}", source=source, key=key
        )
    return k, n


def _positive(value: Any, source: str, key: str, *, required: bool) -> float | None:
    if value is None:
        if required:
            raise TailrightInputError("missing key", source=source, key=key)
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value <= 0:
        raise TailrightInputError(f"expected a positive number (ms), got {value!r}", source=source, key=key)
    return float(value)


def read_telemetry(path: Path, *, source: str, time_zero_ms: float = 0.0) -> Telemetry:
    """The telemetry file ``path`` (see the module docstring), its time shifted by ``time_zero_ms``."""
    import numpy as np

    frame = _read_csv(path, source)
    _require_columns(frame, TELEMETRY_COLUMNS, path)
    channels = [c for c in TELEMETRY_OPTIONAL if c in frame.columns]
    order: list[str] = []
    rows: dict[str, dict[str, list[float]]] = {}
    previous: dict[str, tuple[float, int]] = {}
    for line, values, trial in _rows(frame, path):
        if trial not in rows:
            order.append(trial)
            rows[trial] = {c: [] for c in ("t_ms", "body_angle_deg", *channels)}
        t = _number(str(values["t_ms"]), path, line, "t_ms")
        assert t is not None
        if trial in previous and not t > previous[trial][0]:
            raise TailrightInputError(
                f"time must increase within a trial: {t:g} ms after {previous[trial][0]:g} ms (row "
                f"{previous[trial][1]}) in trial {trial!r}",
                source=str(path),
                key=f"row {line}: t_ms",
            )
        previous[trial] = (t, line)
        rows[trial]["t_ms"].append(t)
        for c in ("body_angle_deg", *channels):
            rows[trial][c].append(_number(str(values[c]), path, line, c) or 0.0)
    traces = []
    for trial in order:
        data = {c: np.asarray(v, dtype=float) for c, v in rows[trial].items()}
        traces.append(
            TelemetryTrace(
                trial,
                (data["t_ms"] - time_zero_ms) * 1e-3,
                np.radians(data["body_angle_deg"]),
                np.radians(data["tail_angle_deg"]) if "tail_angle_deg" in data else None,
                data.get("current_A"),
                data.get("voltage_V"),
            )
        )
    return Telemetry(str(path), tuple(traces))


def body_angle_residuals(telemetry: Telemetry, time: Any, body_angle: Any) -> Any:
    """Simulated minus measured body angle (rad) at every telemetry sample, trial after trial (``time`` s,
    ``body_angle`` rad, increasing time; the simulated angle held at its last value after the run's end)."""
    import numpy as np

    return np.concatenate([np.interp(t.time, time, body_angle) - t.body_angle for t in telemetry.traces])


def body_angle_rms_deg(telemetry: Telemetry, time: Any, body_angle: Any) -> float:
    """RMS deviation (deg) of the measured body angle from a simulated one (:func:`body_angle_residuals`)."""
    import numpy as np

    return float(np.degrees(np.sqrt(np.mean(body_angle_residuals(telemetry, time, body_angle) ** 2))))


def telemetry_frame(telemetry: Telemetry) -> Any:
    """The telemetry as one DataFrame in the file's units (``trial``, ``t_ms``, ``body_angle_deg``, channels)."""
    import numpy as np
    import pandas as pd

    parts = []
    for trace in telemetry.traces:
        columns: dict[str, Any] = {
            "trial": [trace.trial] * len(trace.time),
            "t_ms": trace.time * 1e3,
            "body_angle_deg": np.degrees(trace.body_angle),
        }
        if trace.tail_angle is not None:
            columns["tail_angle_deg"] = np.degrees(trace.tail_angle)
        if trace.current is not None:
            columns["current_A"] = trace.current
        if trace.voltage is not None:
            columns["voltage_V"] = trace.voltage
        parts.append(pd.DataFrame(columns))
    return pd.concat(parts, ignore_index=True)


__all__ = [
    "TELEMETRY_COLUMNS",
    "TELEMETRY_OPTIONAL",
    "TRIAL_COLUMNS",
    "Telemetry",
    "TelemetryTrace",
    "TimeData",
    "body_angle_residuals",
    "body_angle_rms_deg",
    "read_telemetry",
    "read_trials",
    "telemetry_frame",
    "trial_summary",
]
