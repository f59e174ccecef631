"""Check that generated Markdown parses to the tables it means (issue 16)."""

from __future__ import annotations

import re

from markdown_it import MarkdownIt

_PIPE = re.compile(r"(?<!\\)\|")


def table_problems(text: str) -> list[str]:
    """Every table line whose cell count differs from its header's, and every line that starts
    like a table row but is not part of a parsed table (a table broken by a multi-line cell)."""
    md = MarkdownIt("commonmark").enable("table")
    lines = text.splitlines()
    in_table: set[int] = set()
    problems = []
    for tok in md.parse(text):
        if tok.type != "table_open" or tok.map is None:
            continue
        start, end = tok.map
        rows = lines[start:end]
        width = len(_PIPE.findall(rows[0]))
        for k, row in enumerate(rows):
            in_table.add(start + k)
            if len(_PIPE.findall(row)) != width:
                problems.append(f"line {start + k + 1}: {len(_PIPE.findall(row)) - 1} cells, header has {width - 1}: {row[:80]}")
    for k, line in enumerate(lines):
        if line.startswith("|") and k not in in_table:
            problems.append(f"line {k + 1}: a table row outside any parsed table: {line[:80]}")
    return problems
