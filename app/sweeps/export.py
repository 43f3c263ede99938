"""A sweep's points as CSV or Parquet, written chunk by chunk (pyarrow), filters applied.

Columns: index, the configuration fields, feasible, then the stored metrics (float32,
as stored; flags as integers; NaN as empty/null).
"""

from __future__ import annotations

import io
from collections.abc import Iterator

import numpy as np
import pyarrow as pa
import pyarrow.csv as pa_csv
import pyarrow.parquet as pq

from app.physics.errors import DomainError
from app.sweeps.columns import STORED_DTYPE, Rows, column_names
from app.sweeps.plan import SweepPlan
from app.sweeps.query import Condition, chunks, matching

FORMATS = {"csv": "text/csv", "parquet": "application/vnd.apache.parquet"}


def tables(session, sweep_id: int, plan: SweepPlan, conditions: list[Condition]) -> Iterator[pa.Table]:
    """One Arrow table per stored chunk (only the matching points)."""
    for rows, _ in chunks(session, sweep_id, plan):
        yield _table(plan, rows.take(np.flatnonzero(matching(rows, conditions, plan))))


def csv_stream(session, sweep_id: int, plan: SweepPlan, conditions: list[Condition]) -> Iterator[bytes]:
    """CSV bytes, one piece per chunk, the header first."""
    first = True
    for table in tables(session, sweep_id, plan, conditions):
        if table.num_rows == 0 and not first:
            continue
        sink = io.BytesIO()
        pa_csv.write_csv(table, sink, pa_csv.WriteOptions(include_header=first))
        first = False
        yield sink.getvalue()


def write_parquet(session, sweep_id: int, plan: SweepPlan, conditions: list[Condition], sink) -> None:
    """Parquet to a path or binary file, one row group per chunk."""
    writer = None
    try:
        for table in tables(session, sweep_id, plan, conditions):
            writer = writer or pq.ParquetWriter(sink, table.schema, compression="zstd")
            writer.write_table(table)
        if writer is None:  # nothing stored yet: an empty file with the schema
            writer = pq.ParquetWriter(sink, _table(plan, Rows.empty(column_names(plan.mission is not None))).schema)
    finally:
        if writer is not None:
            writer.close()


def write_file(session, sweep_id: int, plan: SweepPlan, path: str) -> None:
    """CSV or Parquet by the file's extension (.csv, .parquet)."""
    if path.endswith(".parquet"):
        write_parquet(session, sweep_id, plan, [], path)
    elif path.endswith(".csv"):
        with open(path, "wb") as out:
            out.writelines(csv_stream(session, sweep_id, plan, []))
    else:
        raise DomainError("the file must end in .csv or .parquet", field="output")


def _table(plan: SweepPlan, rows: Rows) -> pa.Table:
    described = plan.describe(rows.index)
    data = {"index": pa.array(rows.index, pa.int64())}
    for name, values in described.items():
        kind = pa.string() if values.dtype.kind == "U" else (pa.int64() if values.dtype.kind == "i" else pa.float64())
        data[name] = pa.array(values, kind, from_pandas=True)
    data["feasible"] = pa.array(rows.columns["flags"] == 0)
    for name, values in rows.columns.items():
        if name == "flags":
            data[name] = pa.array(values.astype(np.int64))
        elif name == "mission_completed":
            data[name] = pa.array(values == 1.0, mask=np.isnan(values))
        else:
            data[name] = pa.array(values.astype(STORED_DTYPE), from_pandas=True)
    return pa.table(data)
