"""Pareto fronts: a vectorised non-dominated filter and a streaming merge across chunks.

Point a dominates b when a is at least as good in every objective and better in one.
Points with equal objective vectors do not dominate each other, so all of them stay on
the front. The front of a union is the front of the union of the parts' fronts, so a
sweep keeps only the running front in memory, never the space.
"""

from __future__ import annotations

import numpy as np

from app.sweeps.columns import Rows


def minimised(columns: dict[str, np.ndarray], objectives: tuple[tuple[str, str], ...]) -> np.ndarray:
    """(n, d) objective values, negated where the objective is "max"."""
    return np.column_stack([columns[name] * (-1.0 if sense == "max" else 1.0)
                            for name, sense in objectives])


def front_mask(values: np.ndarray) -> np.ndarray:
    """Which rows of finite (n, d) values to minimise no other row dominates."""
    values = np.asarray(values, dtype=float)
    n, d = values.shape
    if n == 0:
        return np.zeros(0, dtype=bool)
    if d == 1:
        return values[:, 0] == values[:, 0].min()
    return _front_2d(values) if d == 2 else _front_nd(values)


def _front_2d(v: np.ndarray) -> np.ndarray:
    """O(n log n): sort by (f1, f2); a point is dominated by an earlier f1 group whose best f2
    is no worse, or within its own f1 group by a strictly better f2."""
    order = np.lexsort((v[:, 1], v[:, 0]))
    first, second = v[order, 0], v[order, 1]
    starts = np.r_[True, first[1:] != first[:-1]]
    group = np.cumsum(starts) - 1
    group_best = second[starts]
    before = np.r_[np.inf, np.minimum.accumulate(group_best)[:-1]]
    dominated = (before[group] <= second) | (group_best[group] < second)
    mask = np.empty(v.shape[0], dtype=bool)
    mask[order] = ~dominated
    return mask


def _front_nd(v: np.ndarray) -> np.ndarray:
    """O(n * front): in lexicographic order a dominator comes before what it dominates, so
    each surviving point in turn removes everything it dominates."""
    order = np.lexsort(v.T[::-1])
    candidates, where = v[order], order
    i = 0
    while i < candidates.shape[0]:
        point = candidates[i]
        keep = ~(np.all(candidates >= point, axis=1) & np.any(candidates > point, axis=1))
        i = int(np.count_nonzero(keep[:i])) + 1
        candidates, where = candidates[keep], where[keep]
    mask = np.zeros(v.shape[0], dtype=bool)
    mask[where] = True
    return mask


class Front:
    """The running front of a sweep: add chunk fronts (or any points) in any order."""

    def __init__(self, objectives: tuple[tuple[str, str], ...], rows: Rows) -> None:
        self.objectives = objectives
        self.rows = rows.take(np.zeros(0, dtype=np.int64))
        self.add(rows)

    def add(self, rows: Rows) -> None:
        if len(rows) == 0:
            return
        merged = Rows.concat([self.rows, rows])
        values = minimised(merged.columns, self.objectives)
        finite = np.flatnonzero(np.isfinite(values).all(axis=1))
        kept = finite[front_mask(values[finite])]
        ordered = kept[np.lexsort((merged.index[kept], *values[kept].T[::-1]))]
        self.rows = merged.take(ordered)

    def __len__(self) -> int:
        return len(self.rows)
