"""The report's text primitives: a number with fixed decimals, a Markdown table cell."""

from __future__ import annotations


def fixed(value: float, digits: int, sign: bool = False) -> str:
    """``value`` with ``digits`` decimals; never ``-0.0`` (noise below the last digit must not flip the text)."""
    rounded = round(value, digits) + 0.0
    return f"{rounded:+.{digits}f}" if sign else f"{rounded:.{digits}f}"


def cell(text: str) -> str:
    """``text`` as one Markdown table cell: ``|`` escaped, newlines as spaces."""
    return str(text).replace("|", "\\|").replace("\n", " ")


__all__ = ["cell", "fixed"]
