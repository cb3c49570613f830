"""The type of JSON-ready values (what ``to_dict`` methods return)."""

from __future__ import annotations

from typing import TypeAlias, Union

#: A value :func:`json.dumps` writes as is.
JSON: TypeAlias = Union[bool, int, float, str, list["JSON"], dict[str, "JSON"], None]  # noqa: UP007
#: A JSON object.
JSONDict: TypeAlias = dict[str, JSON]
