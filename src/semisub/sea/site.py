"""A site's sea states: a scatter diagram of (Hs, Tp) with occurrence probabilities."""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..errors import ConfigError
from ..fileio import is_number


@dataclass(frozen=True)
class ScatterDiagram:
    """Occurrence probabilities ``probability[i, j]`` of the sea state (hs[i], tp[j]).

    The probabilities are kept as given; :attr:`weights` normalises them to sum 1 over the
    diagram (a truncated diagram then speaks for the states it holds).
    """

    hs: NDArray[np.float64]
    tp: NDArray[np.float64]
    probability: NDArray[np.float64]

    def __post_init__(self) -> None:
        p = np.asarray(self.probability, float)
        if p.shape != (len(self.hs), len(self.tp)):
            raise ConfigError(f"sweep.probability has shape {p.shape}: it needs ({len(self.hs)}, {len(self.tp)}) "
                              "(rows sweep.hs, columns sweep.tp)")
        bad = np.argwhere(~np.isfinite(p) | (p < 0))
        if bad.size:
            i, j = (int(x) for x in bad[0])
            raise ConfigError(f"sweep.probability row {i + 1}, column {j + 1} (Hs {self.hs[i]:g} m, Tp {self.tp[j]:g} s) "
                              f"= {p[i, j]:g} is not allowed: a probability is a finite number >= 0")
        if p.sum() <= 0:
            raise ConfigError("sweep.probability is not allowed: every value is 0; the sum must be positive")
        for key, values in (("sweep.hs", list(self.hs)), ("sweep.tp", list(self.tp))):
            twice = sorted({float(v) for v in values if values.count(v) > 1})
            if twice:
                at = [k for k, v in enumerate(values) if v == twice[0]]
                raise ConfigError(f"{key} lists {twice[0]:g} twice (entries {at[0] + 1} and {at[1] + 1}): each bin once; "
                                  "merge the two rows' (columns') probabilities into one")

    @property
    def weights(self) -> NDArray[np.float64]:
        p = np.asarray(self.probability, float)
        return p / p.sum()

    def states(self) -> list[tuple[float, float, float]]:
        """(hs, tp, probability) of every sea state with a non-zero probability."""
        p = np.asarray(self.probability, float)
        return [(float(h), float(t), float(p[i, j])) for i, h in enumerate(self.hs)
                for j, t in enumerate(self.tp) if p[i, j] > 0]

    def most_probable(self) -> tuple[float, float]:
        i, j = np.unravel_index(int(np.argmax(self.probability)), np.shape(self.probability))
        return float(self.hs[i]), float(self.tp[j])


SCATTER_COLUMNS = ("hs", "tp", "probability")
"""The scatter CSV's columns, in the order a file without a header gives them."""
MAX_SCATTER_ROWS = 100_000
"""Most data rows a scatter CSV may have (a 300 × 300 diagram is 90,000 bins)."""


def _scatter_header(fields: list[str]) -> list[str] | None:
    """The column names of a header line (``hs``, ``tp``, ``probability`` in any order, any case, a
    unit in brackets allowed: ``Hs [m]``), or None when the line is not a header."""
    import re

    names = [re.sub(r"\s*[\[(].*[\])]\s*$", "", f.strip()).strip().lower() for f in fields]
    if all(is_number(f) for f in fields):
        return None
    return names


def read_scatter_csv(path: str | os.PathLike, key: str = "sweep.scatter_file") -> ScatterDiagram:
    """A CSV of ``hs,tp,probability`` rows → :class:`ScatterDiagram`, read by column name.

    The first non-comment line is a header (``hs``, ``tp``, ``probability`` in any order, any case,
    optionally with a unit: ``Hs [m]``) or, when every field is a number, the first data row with
    the columns in that order.  Every row has every column, each a finite number (hs > 0 m,
    tp > 0 s, probability >= 0); a bin may appear once.  Bins the file does not list have
    probability 0 (the scatter-table convention), said in one log line.  ``#`` starts a comment
    line; a UTF-8 byte-order mark is allowed.  Anything else is refused in one line naming the
    file and the line: the reader never guesses.
    """
    import logging

    p = Path(path)
    where = f"{key} = {str(p)!r}"
    if not p.is_file():
        raise ConfigError(f"{where} does not exist" if not p.exists() else f"{where} is not a file")
    raw = p.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise ConfigError(f"{where} line {line} is not UTF-8 text (byte {exc.start}): save the CSV as UTF-8") from None
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise ConfigError(f"{where} line {line} holds a NUL byte: not a text CSV")
    columns: list[str] | None = None
    rows: dict[tuple[float, float], tuple[float, int]] = {}
    for n, row in enumerate(csv.reader(text.splitlines()), 1):
        if not row or not "".join(row).strip() or row[0].strip().startswith("#"):
            continue
        if columns is None:
            header = _scatter_header(row)
            if header is not None:
                unknown = [h for h in header if h not in SCATTER_COLUMNS]
                missing = [c for c in SCATTER_COLUMNS if c not in header]
                if unknown or missing or len(set(header)) != len(header):
                    raise ConfigError(
                        f"{where} line {n} {','.join(row)[:80]!r} is neither a header naming the columns "
                        f"{', '.join(SCATTER_COLUMNS)} (each once, any order) nor a row of numbers")
                columns = header
                continue
            columns = list(SCATTER_COLUMNS)
        if len(row) != len(columns):
            raise ConfigError(f"{where} line {n} has {len(row)} fields, not {len(columns)} "
                              f"({','.join(columns)}): {','.join(row)[:80]!r}")
        try:
            vals = {c: float(v) for c, v in zip(columns, row)}
        except ValueError:
            raise ConfigError(f"{where} line {n} is not {','.join(columns)} numbers: {','.join(row)[:80]!r}") from None
        h, t, q = vals["hs"], vals["tp"], vals["probability"]
        if not all(math.isfinite(v) for v in (h, t, q)) or h <= 0 or t <= 0 or q < 0:
            raise ConfigError(f"{where} line {n} ({','.join(row)[:80]}) is not allowed: hs > 0 m, tp > 0 s and "
                              "probability >= 0, all finite")
        if (h, t) in rows:
            raise ConfigError(f"{where} line {n} repeats the bin hs = {h:g} m, tp = {t:g} s of line "
                              f"{rows[(h, t)][1]}: give each bin once")
        rows[(h, t)] = (q, n)
        if len(rows) > MAX_SCATTER_ROWS:
            raise ConfigError(f"{where} has more than {MAX_SCATTER_ROWS} rows: not allowed (a sweep of that many "
                              "sea states would not finish)")
    if not rows:
        raise ConfigError(f"{where} has no rows of hs,tp,probability")
    hs = sorted({h for h, _ in rows})
    tp = sorted({t for _, t in rows})
    prob = np.zeros((len(hs), len(tp)))
    for (h, t), (q, _) in rows.items():
        prob[hs.index(h), tp.index(t)] = q
    if prob.sum() <= 0:
        raise ConfigError(f"{where} is not allowed: its probabilities sum to 0")
    if not text.endswith(("\n", "\r")):
        raise ConfigError(f"{where} line {n} does not end the file with a newline: the file looks truncated (its "
                          "last row may be cut short); if it is complete, end it with a newline")
    total = float(prob.sum())
    if not any(abs(total - full) <= 1e-3 * full for full in (1.0, 100.0)):
        logging.getLogger(__name__).warning("%s: the probabilities sum to %.6g, not 1 or 100 %%: each is weighted by "
                                            "its share of that sum (a partial diagram speaks for the states it "
                                            "holds)", p, total)
    absent = prob.size - len(rows)
    if absent:
        logging.getLogger(__name__).warning("%s lists %d of the %d × %d bins of its hs and tp; the %d it omits have "
                                            "probability 0", p, len(rows), len(hs), len(tp), absent)
    return ScatterDiagram(np.array(hs), np.array(tp), prob)
