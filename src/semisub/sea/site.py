"""A site's sea states: a scatter diagram of (Hs, Tp) with occurrence probabilities."""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..errors import ConfigError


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
        if np.any(p < 0) or not np.all(np.isfinite(p)) or p.sum() <= 0:
            raise ConfigError("sweep.probability is not allowed: values must be finite and >= 0 with a positive sum")
        if len(set(self.hs)) != len(self.hs) or len(set(self.tp)) != len(self.tp):
            raise ConfigError("sweep.hs / sweep.tp list a value twice")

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


def read_scatter_csv(path: str | os.PathLike) -> ScatterDiagram:
    """A CSV of ``hs,tp,probability`` rows (a header line allowed) → :class:`ScatterDiagram`."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"sweep.scatter_file = {str(p)!r} does not exist")
    rows = []
    with p.open(newline="") as fh:
        for n, row in enumerate(csv.reader(fh), 1):
            if not row or row[0].strip().startswith("#"):
                continue
            try:
                rows.append(tuple(float(v) for v in row[:3]))
            except ValueError:
                if n == 1:
                    continue
                raise ConfigError(f"sweep.scatter_file line {n} is not hs,tp,probability: {','.join(row)[:60]!r}") from None
    if not rows:
        raise ConfigError(f"sweep.scatter_file = {str(p)!r} has no rows")
    hs = sorted({r[0] for r in rows})
    tp = sorted({r[1] for r in rows})
    prob = np.zeros((len(hs), len(tp)))
    for h, t, q in rows:
        prob[hs.index(h), tp.index(t)] += q
    return ScatterDiagram(np.array(hs), np.array(tp), prob)
