"""Read an RCbenchmark / Tyto Robotics CSV export into numeric columns, SI-scaled.

Handles what real exports hold: a UTF-8 byte-order mark, CRLF line ends, a trailing
separator on every line (an empty last column), ``,`` or ``;`` separators (``;`` files
may use decimal commas), units in the headers, text columns ("App message"). Empty cells
become NaN; a cell that is not a number in a column we use is refused with its row.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field

import numpy as np

from app.importers.units import Column, recognise
from app.physics.errors import DomainError

MAX_FILE_BYTES = 8 * 1024 * 1024
MAX_ROWS = 100_000


@dataclass(frozen=True)
class StandTable:
    """Recognised columns of one file: quantity -> SI values (NaN where a cell is empty).

    units: quantity -> unit as written in the header; separator: ``,`` or ``;``;
    rows: data rows read (blank lines skipped).
    """

    values: dict[str, np.ndarray]
    columns: dict[str, Column]
    separator: str
    rows: int
    ignored_headers: tuple[str, ...] = field(default=())

    def has(self, quantity: str) -> bool:
        return quantity in self.values and bool(np.any(np.isfinite(self.values[quantity])))


def decode(data: bytes, max_bytes: int = MAX_FILE_BYTES) -> str:
    """The file's text: UTF-8 (with or without byte-order mark)."""
    if not isinstance(data, (bytes, bytearray)):
        raise DomainError("expected the file's bytes", field="file")
    if len(data) > max_bytes:
        raise DomainError(
            f"file too large: {len(data):,} bytes; the limit is {max_bytes:,} bytes", field="file")
    if not data.strip():
        raise DomainError("the file is empty", field="file")
    try:
        return bytes(data).decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise DomainError(
            f"the file is not UTF-8 text (byte {error.start}): export it again as CSV",
            field="file") from None


def _separator(header_line: str) -> str:
    return ";" if header_line.count(";") > header_line.count(",") else ","


def _number(cell: str, separator: str) -> float:
    text = cell.strip()
    if not text:
        return math.nan
    if separator == ";" and "," in text and "." not in text:
        text = text.replace(",", ".")  # decimal comma of a ;-separated export
    value = float(text)  # ValueError for text
    if not math.isfinite(value):
        raise ValueError(text)
    return value


def read_table(data: bytes, max_bytes: int = MAX_FILE_BYTES,
               max_rows: int = MAX_ROWS) -> StandTable:
    """Parse and scale the recognised columns (see app.importers.units)."""
    text = decode(data, max_bytes).lstrip("\r\n")
    separator = _separator(text.split("\n", 1)[0])
    reader = csv.reader(io.StringIO(text), delimiter=separator)
    header = next(reader)
    columns: dict[str, Column] = {}
    ignored = []
    for index, name in enumerate(header):
        if not name.strip():
            continue  # the empty column after a trailing separator
        column = recognise(index, name)
        if column is None:
            ignored.append(name.strip())
        elif column.quantity not in columns:
            columns[column.quantity] = column
    if not columns:
        found = ", ".join(repr(h.strip()) for h in header if h.strip()) or "none"
        raise DomainError(
            "wrong columns: none of thrust, torque, speed, voltage, current or ESC signal "
            f"found; headers: {found}", field="file")
    collected: dict[str, list[float]] = {q: [] for q in columns}
    rows = 0
    for line_number, cells in enumerate(reader, start=2):
        if not any(c.strip() for c in cells):
            continue
        rows += 1
        if rows > max_rows:
            raise DomainError(f"file too large: more than {max_rows:,} data rows", field="file")
        for quantity, column in columns.items():
            cell = cells[column.index] if column.index < len(cells) else ""
            try:
                collected[quantity].append(_number(cell, separator) * column.factor)
            except ValueError:
                raise DomainError(
                    f"non-numeric cell: line {line_number}, column {column.header!r} holds "
                    f"{cell.strip()[:40]!r}", field="file") from None
    values = {q: np.asarray(v, dtype=float) for q, v in collected.items()}
    return StandTable(values=values, columns=columns, separator=separator, rows=rows,
                      ignored_headers=tuple(ignored))
