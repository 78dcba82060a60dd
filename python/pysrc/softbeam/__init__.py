"""softbeam: finite-strain mechanics and stability of soft beams, from Python.

The functions mirror the ``softbeam`` command line and return plain dicts with the same fields
as its JSON output; the columns of a traced path and of a sweep are NumPy ``float64`` arrays.
All quantities are nondimensional (forces in mu B H, moments in mu B H^2, lengths in L,
``load_ei`` = F L^2/EI or q L^3/EI with EI = mu B H^3/3); see the project's README and
docs/theory.md.

Errors: :class:`SceneError` (a ``ValueError``) for bad input, its message naming the key or
argument and the valid range; :class:`SolverError` (a ``RuntimeError``) for a solver failure,
with ``.partial`` holding the records computed before it. Ctrl-C stops a long computation and
raises ``KeyboardInterrupt`` with ``.partial`` set likewise.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Mapping, Sequence, Tuple, Union

from . import _softbeam
from ._softbeam import SceneError, SolverError

__all__ = ["critical", "run", "sweep", "SceneError", "SolverError", "__version__"]
__version__ = _softbeam.__version__

Scene = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _scene_arg(scene: Scene) -> Union[str, Dict[str, Any]]:
    """A TOML text or a dict from a TOML text, a path to a scene file, or a dict."""
    if isinstance(scene, Mapping):
        return dict(scene)
    if isinstance(scene, os.PathLike):
        scene = os.fspath(scene)
    if isinstance(scene, str):
        # A one-line string naming an existing file is a path; anything else is TOML text.
        if "\n" not in scene and os.path.isfile(scene):
            with open(scene, encoding="utf-8") as f:
                return f.read()
        return scene
    raise SceneError(
        f"scene: expected a TOML string, a path or a dict of scene keys, not {type(scene).__name__}"
    )


def critical(
    model: str,
    bc: str,
    slenderness: float,
    mode: int = 1,
    method: str = "analytic",
    elements: int | None = None,
    order: int | None = None,
    thickness_elements: int | None = None,
    strip_element: str | None = None,
) -> Dict[str, Any]:
    """Critical load of the straight column: the fields of ``softbeam critical --format json``.

    ``model``: a law (``euler``, ``eb``, ``timoshenko``, ``timoshenko-exact``, ``linear``,
    ``linear-unshearable``) or ``slab`` (the exact plane-strain slab); ``bc``: ``pinned``,
    ``clamped`` or ``cantilever``; ``slenderness`` = L/H; ``method``: ``analytic`` (closed form,
    microseconds) or ``discrete`` (the discretised column, ``elements`` of degree ``order``).
    ``model="plane-strain"`` is the 2-D strip (always discrete; ``order`` 2..4 is its element
    degree, ``thickness_elements`` its elements across; without it the search starts on 4
    and doubles them, up to 16, while the point found lies past the mesh's spurious onset; the
    result's ``thickness_elements`` names the mesh used). ``strip_element``:
    ``"quadrilateral"`` (the default, Qk / P(k-1)-disc) or ``"scott-vogelius"`` (P2 / P1-disc on
    split triangles, order 2: no spurious modes, upper bounds between platens, 8 across unless
    given, less accurate per unknown); the result's ``strip_element`` names it.
    ``critical_load`` is P/(mu B H) (compression positive), ``error_vs_slab`` = P/P_slab - 1.
    """
    return _softbeam.critical(
        model,
        bc,
        float(slenderness),
        int(mode),
        method,
        elements,
        order,
        thickness_elements,
        strip_element,
    )


def run(scene: Scene) -> Dict[str, Any]:
    """Runs a scene (TOML text, a path to a ``.toml`` file, or a dict with the scene file's keys).

    Returns the fields of ``softbeam run --format json``; for a path or post-buckling analysis
    ``records`` is a dict of columns (``load``, ``load_ei``, ``tip_x``, ``tip_y``,
    ``tip_rotation``, ``mid_deflection``, ``end_shortening`` as float64 arrays, ``step`` as
    int64, ``stable`` and ``special`` as lists).
    """
    return _softbeam.run(_scene_arg(scene))


def sweep(
    scene: Scene,
    vary: Union[Mapping[str, Sequence[Any]], Sequence[Tuple[str, Sequence[Any]]]],
) -> Dict[str, Any]:
    """Runs ``scene`` at every point of the product of ``vary`` (first key slowest), in parallel.

    ``vary`` maps dotted scene keys (``beam.slenderness``, ``beam.law``, ``load.0.scale``, ...) to
    lists of values. Returns the columns of ``softbeam sweep``: the varied keys, the results and
    ``error`` (``None`` where the point succeeded); numeric columns are float64 arrays.
    """
    items = list(vary.items()) if isinstance(vary, Mapping) else list(vary)
    pairs = []
    for item in items:
        key, values = item
        if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
            raise SceneError(f"vary: `{key}` needs a list of values")
        pairs.append((str(key), list(values)))
    return _softbeam.sweep(_scene_arg(scene), pairs)
