"""Fast JSON for computed results: orjson serialises dataclasses and turns NaN into null."""

from __future__ import annotations

from typing import Any

import orjson
from fastapi.responses import Response


class DataJSONResponse(Response):
    media_type = "application/json"

    def render(self, content: Any) -> bytes:
        return orjson.dumps(content, option=orjson.OPT_SERIALIZE_NUMPY)
