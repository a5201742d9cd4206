"""Mesh files of scene shapes: read with trimesh as the file gives its vertices (a processed load
drops NaN vertices silently), every vertex checked, then merged and scaled to metres."""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from kitcomp.errors import LoadError, ModelError
from kitcomp.loaders.sniff import read_bytes

#: Mesh files larger than this are refused before being read (bytes).
MAX_MESH_BYTES = 256 * 1024 * 1024
#: Farthest an object may lie from the world origin, and largest size (metres): a kitting cell
#: is not a thousand kilometres across, and beyond this the geometry loses its precision.
MAX_EXTENT = 1e6


@dataclass(frozen=True)
class MeshLimits:
    """Where mesh files may lie (the scene's folder tree, unless `mesh_outside`) and how large."""

    base_dir: Path
    max_bytes: int = MAX_MESH_BYTES
    mesh_outside: bool = False


def mesh_vertices(path: Path, scale: float, where: str, limits: MeshLimits) -> NDArray[np.float64]:
    """The vertices of mesh file `path` (any format trimesh reads), size-checked before reading,
    in metres (`scale`: metres per unit of the file), every one finite and within MAX_EXTENT;
    `where` names the reference to it in errors."""
    file = path.relative_to(limits.base_dir) if path.is_relative_to(limits.base_dir) else path
    if not path.exists():
        raise LoadError(f"mesh file not found: {path}", where)
    root = limits.base_dir.resolve()
    if not limits.mesh_outside and not path.resolve().is_relative_to(root):
        raise LoadError(f"mesh file {file} lies outside the scene's folder {root} (mesh paths "
                        "are relative to the scene file; --allow-mesh-outside reads it anyway)",
                        where)
    try:
        data = read_bytes(path, limits.max_bytes)
    except LoadError as e:
        raise LoadError(f"mesh file {path}: {e.what}", where) from None
    from kitcomp.resources import optional_import

    trimesh = optional_import("trimesh", "mesh", f"{where}: a mesh shape")

    try:
        # process=False: every vertex as the file gives it (processing drops NaN ones silently)
        mesh = trimesh.load(io.BytesIO(data), file_type=path.suffix.lstrip(".").lower(),
                            force="mesh", process=False)
    except Exception as e:  # trimesh raises many kinds for a bad file
        raise LoadError(f"cannot read mesh file {path}: {e}", where) from None
    if not isinstance(mesh, trimesh.Trimesh):
        raise LoadError(f"mesh file {path} does not hold a triangle mesh", where)
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    if vertices.ndim != 2 or vertices.shape[0] == 0:
        raise ModelError(f"mesh file {path} has no vertices", where)
    _check_vertices(vertices, scale, path, where)
    mesh.merge_vertices()  # the vertices a processed load keeps: an STL repeats each per facet
    return np.asarray(mesh.vertices, dtype=np.float64) * scale


def _check_vertices(vertices: NDArray[np.float64], scale: float, path: Path, where: str) -> None:
    """A vertex that is not finite, or lies beyond MAX_EXTENT once scaled to metres, is refused,
    naming it (its number in the file, from 1)."""
    finite = np.isfinite(vertices).all(axis=1)
    with np.errstate(over="ignore", invalid="ignore"):
        scaled = vertices * scale
        far = ~(np.abs(scaled) <= MAX_EXTENT).all(axis=1)
    if not finite.all() or far.any():
        k = int(np.argmin(finite)) if not finite.all() else int(np.argmax(far))
        what = ("is not a finite number" if not np.isfinite(vertices[k]).all() else
                f"lies more than {MAX_EXTENT:.0e} m from the mesh's origin")
        shown = ", ".join(f"{c:g}" for c in vertices[k])
        raise ModelError(f"mesh file {path}: vertex {k + 1} ({shown}) {what}", where)
