"""Top-k per objective, merged across chunks like the front (ties go to the lower index)."""

from __future__ import annotations

import numpy as np

from app.sweeps.columns import Rows


def best(rows: Rows, name: str, sense: str, k: int) -> Rows:
    """The ``k`` rows best in ``name`` (finite values only), best first."""
    values = rows.columns[name] * (-1.0 if sense == "max" else 1.0)
    finite = np.flatnonzero(np.isfinite(values))
    order = finite[np.lexsort((rows.index[finite], values[finite]))]
    return rows.take(order[:k])


class TopK:
    """The running top ``k`` of each objective."""

    def __init__(self, objectives: tuple[tuple[str, str], ...], k: int, rows: Rows) -> None:
        self.objectives = objectives
        self.k = k
        self.best = {name: best(rows, name, sense, k) for name, sense in objectives}

    def add(self, rows: Rows, only: str | None = None) -> None:
        """Candidates for every objective, or for objective ``only`` (a chunk's own top-k)."""
        if len(rows) == 0:
            return
        for name, sense in self.objectives:
            if only in (None, name):
                self.best[name] = best(Rows.concat([self.best[name], rows]), name, sense, self.k)
