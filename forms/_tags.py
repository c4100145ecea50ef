# The cell and facet tag numbers, read from the one place that defines them
# (cpp/anxfsi/core/tags.h), so the UFL's tagged measures cannot drift from
# the meshes and solvers. The build re-runs FFCx when the header changes.
import os
import re

_HEADER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                       "cpp", "anxfsi", "core", "tags.h")


def _enum(name):
    with open(_HEADER) as f:
        text = f.read()
    body = re.search(r"enum\s+" + name + r"\s*:[^{]*\{([^}]*)\}", text)
    if body is None:
        raise RuntimeError(f"{_HEADER}: enum {name} not found")
    return {k: int(v) for k, v in
            re.findall(r"(\w+)\s*=\s*(\d+)\s*,", body.group(1))}


CELL = _enum("Cell")
FACET = _enum("Facet")
INLET, OUTLET, FSI = FACET["inlet"], FACET["outlet"], FACET["fsi"]
