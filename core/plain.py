"""Plain JSON values from model data: what ``to_dict``/``to_columns`` results become in a file."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np


def plain_json(value: Any) -> Any:
    """Numpy arrays and scalars, tuples and mappings turned into JSON's lists, floats and dicts."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {str(key): plain_json(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [plain_json(item) for item in value]
    return value
