"""Pareto fronts and top-k: the vectorised filter and the streaming merge against brute force,
and a stored sweep's front against the brute-force front of all its stored points."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from app.sweeps.columns import Rows
from app.sweeps.pareto import Front, front_mask, minimised
from app.sweeps.ranking import TopK, best
from tests.sweeps.conftest import SMALL, brute_front, run_sweep, stored_points

# Small integers give many ties and duplicate points, the cases a front gets wrong.
values = st.integers(1, 4).flatmap(
    lambda d: arrays(np.float64, st.tuples(st.integers(0, 60), st.just(d)), elements=st.integers(0, 6)))


@given(values)
def test_front_mask_equals_brute_force(points):
    assert front_mask(points).tolist() == brute_front(points).tolist()


@given(values, st.integers(1, 7), st.randoms(use_true_random=False))
def test_streaming_merge_in_any_order_equals_the_front_of_everything(points, parts, rng):
    objectives = tuple((f"f{i}", "min" if i % 2 else "max") for i in range(points.shape[1]))
    rows = Rows(np.arange(points.shape[0], dtype=np.int64), {n: points[:, i] for i, (n, _) in enumerate(objectives)})
    order = list(range(points.shape[0]))
    rng.shuffle(order)
    front = Front(objectives, Rows.empty(tuple(rows.columns)))
    for piece in np.array_split(np.array(order, dtype=np.int64), parts):
        front.add(rows.take(piece))
    expected = np.flatnonzero(brute_front(minimised(rows.columns, objectives)))
    assert sorted(front.rows.index.tolist()) == expected.tolist()


@given(values, st.integers(0, 5), st.integers(1, 5))
def test_streaming_top_k_equals_a_full_sort(points, k, parts):
    rows = Rows(np.arange(points.shape[0], dtype=np.int64), {"f": points[:, 0]})
    top = TopK((("f", "max"),), k, Rows.empty(("f",)))
    for piece in np.array_split(np.arange(points.shape[0]), parts):
        top.add(rows.take(piece))
    expected = sorted(range(points.shape[0]), key=lambda i: (-points[i, 0], i))[:k]
    assert top.best["f"].index.tolist() == expected
    assert best(rows, "f", "max", k).index.tolist() == expected


def test_a_sweeps_front_is_the_brute_force_front_of_its_stored_points(sessions):
    sweep_id = run_sweep(sessions, SMALL)
    plan, rows, summary = stored_points(sessions, sweep_id)
    assert len(rows) == plan.size == summary["points"] == 6048
    feasible = rows.take(np.flatnonzero(rows.columns["flags"] == 0))
    assert summary["feasible"] == len(feasible) > 100
    expected = feasible.index[brute_front(minimised(feasible.columns, plan.spec.objectives))]
    assert sorted(p["index"] for p in summary["pareto"]) == sorted(expected.tolist())
    assert summary["pareto_size"] == len(expected) >= 2
    by_capacity = sorted(feasible.index.tolist(), key=lambda i: (-rows.columns["payload_capacity_kg"][i], i))
    assert [p["index"] for p in summary["top_k"]["payload_capacity_kg"]] == by_capacity[:5]
