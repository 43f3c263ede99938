"""What a sweep knows while it runs: counts, the running front and top-k, from chunk
summaries added in any order (stored ones on resume, new ones as they finish)."""

from __future__ import annotations

from app.sweeps.columns import Rows, column_names
from app.sweeps.pareto import Front
from app.sweeps.plan import SweepPlan
from app.sweeps.points import as_points
from app.sweeps.ranking import TopK


class Aggregate:
    def __init__(self, plan: SweepPlan) -> None:
        self.plan = plan
        empty = Rows.empty(column_names(plan.mission is not None))
        self.front = Front(plan.spec.objectives, empty)
        self.top = TopK(plan.spec.objectives, plan.spec.top_k, empty)
        self.done: set[int] = set()
        self.points_done = self.feasible = self.eligible = 0
        self.missions = {"simulated": 0, "completed": 0}

    def add(self, chunk_index: int, start: int, stop: int, summary: dict) -> None:
        if chunk_index in self.done:
            return
        self.done.add(chunk_index)
        self.points_done += stop - start
        self.feasible += summary["feasible"]
        self.eligible += summary["eligible"]
        self.front.add(Rows.from_json(summary["front"]))
        for name, rows in summary["top_k"].items():
            self.top.add(Rows.from_json(rows), only=name)
        for key in self.missions:
            self.missions[key] += (summary.get("missions") or {}).get(key, 0)

    def counts(self) -> dict:
        """The small summary written with every progress update."""
        plan = self.plan
        out = {"points": plan.size, "points_done": self.points_done, "chunks": plan.chunk_count,
               "chunks_done": len(self.done), "feasible": self.feasible, "pareto_size": len(self.front),
               "objectives": dict(plan.spec.objectives), "skipped": list(plan.skipped)}
        if plan.mission is not None:
            out.update(eligible=self.eligible, missions=dict(self.missions))
        return out

    def final(self) -> dict:
        """counts() with the front and the top-k as points."""
        return {**self.counts(), "pareto": as_points(self.plan, self.front.rows),
                "top_k": {name: as_points(self.plan, rows) for name, rows in self.top.best.items()}}
