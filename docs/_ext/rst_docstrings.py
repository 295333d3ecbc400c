"""A griffe extension for the API reference: tailright's reST-flavoured docstrings as Markdown.

The docstrings are written for readers of the source (and ``help()``): Sphinx roles such as
``:func:`~tailright.physics.api.simulate_righting``` and reST literal blocks introduced
by ``::``. mkdocstrings renders Markdown, where both would show as raw text, so before a
docstring is parsed this extension rewrites

* a role ``:func:`~a.b.c``` as the code span `` `c` `` (``~``: the last name only) and
  ``:mod:`a.b``` as `` `a.b` `` (no link: a link to an object not on a page would fail
  ``mkdocs build --strict``);
* double-backquoted reST literals ````x```` as `` `x` ``;
* a paragraph ending in ``::`` followed by an indented block as that paragraph ending in ``:``
  and a fenced code block.

Listed in ``mkdocs.yml`` under the python handler's ``extensions``.
"""

from __future__ import annotations

import re
from typing import Any

import griffe

_ROLE = re.compile(r":(?:py:)?(?:func|meth|class|mod|data|attr|obj|exc|const|ref|term):`(~?)([^`<]+?)(?:\s*<[^>]*>)?`")
_LITERAL = re.compile(r"``(.+?)``")


def _role(match: re.Match[str]) -> str:
    short, target = match.group(1), match.group(2).strip()
    return f"`{target.rsplit('.', 1)[-1] if short else target}`"


def _literal_blocks(text: str) -> str:
    lines = text.split("\n")
    out: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.rstrip().endswith("::") and not line.strip().startswith(".."):
            head = line.rstrip()[:-2].rstrip()
            out.append(head + ":" if head.strip() else "")
            base = len(line) - len(line.lstrip())
            j = i + 1
            block: list[str] = []
            while j < len(lines) and (not lines[j].strip() or len(lines[j]) - len(lines[j].lstrip()) > base):
                block.append(lines[j])
                j += 1
            while block and not block[-1].strip():
                block.pop()
            body = [b for b in block if b.strip()]
            if body:
                indent = min(len(b) - len(b.lstrip()) for b in body)
                pad = " " * base
                out.extend(["", pad + "```"])
                out.extend(pad + b[indent:] if b.strip() else "" for b in block)
                out.extend([pad + "```", ""])
                i = j
                continue
        out.append(line)
        i += 1
    return "\n".join(out)


def markdown(text: str) -> str:
    """The docstring ``text`` with roles, reST literals and literal blocks as Markdown."""
    text = _literal_blocks(text)
    parts = re.split(r"(```.*?```)", text, flags=re.DOTALL)
    for k in range(0, len(parts), 2):  # outside fenced blocks only
        parts[k] = _LITERAL.sub(r"`\1`", _ROLE.sub(_role, parts[k]))
    return "".join(parts)


class RstDocstrings(griffe.Extension):
    """Rewrite every docstring once it is loaded (modules, classes, functions, attributes)."""

    def on_instance(self, *, obj: griffe.Object, **kwargs: Any) -> None:
        if obj.docstring is not None:
            obj.docstring.value = markdown(obj.docstring.value)
