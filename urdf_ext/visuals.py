"""Link geometry for drawing: the description's visuals, read as its format defines them.

- URDF and xacro: each link's ``<visual>`` (``<origin>``; ``box``, ``cylinder``, ``sphere``
  or ``mesh`` with ``scale``);
- SDFormat: each top-level link's ``<visual>`` (``<pose>`` in the link frame; ``box``,
  ``cylinder``, ``sphere``, ``capsule``, ``ellipsoid``, ``mesh`` with ``uri`` and ``scale``);
- MJCF: the geoms MuJoCo compiles, in their bodies (mesh assets are not read for MJCF:
  mechscrew compiles MJCF without them, so primitive geoms only).

Meshes (STL, OBJ, PLY, and what else trimesh reads) are read like included files: only
under the model's folder, the package folders and ``ROS_PACKAGE_PATH`` (``package://NAME``
and ``model://NAME`` are looked up there), at most :data:`MAX_MESH_BYTES` a file (compressed
containers, ``.zip``, ``.3mf``, ``.bz2``…, at most that much once decompressed:
:mod:`urdf_ext._unpack`), :data:`MAX_TOTAL_MESH_BYTES` in all, each file once however many
visuals refer to it, and simplified by vertex clustering to at most
:data:`MAX_MESH_TRIANGLES` triangles each, :data:`MAX_TOTAL_TRIANGLES` in all. At most
:data:`MAX_VISUALS` visuals are built. A mesh that cannot be read is a remark, and its link
is drawn without it. Nothing here can fail the analysis.
"""

from __future__ import annotations

import io
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from lxml import etree

from . import _guard, _unpack, _xml
from ._mesh_log import TrimeshLog
from ._xacro import InputPolicy, expansion
from .exceptions import UrdfExtError

if TYPE_CHECKING:
    from ._model import ClosedLoopModel

__all__ = ["MAX_MESH_BYTES", "MAX_MESH_TRIANGLES", "MAX_TOTAL_MESH_BYTES", "MAX_TOTAL_TRIANGLES", "MAX_VISUALS",
           "Visual", "Visuals", "read_visuals"]

#: Largest mesh file read, and largest a compressed one may expand to [bytes].
MAX_MESH_BYTES = 32 << 20
#: Most mesh bytes read in all, each file counted once, decompressed [bytes]; further meshes are left out.
MAX_TOTAL_MESH_BYTES = 128 << 20
#: Most triangles kept of one mesh (vertex clustering beyond).
MAX_MESH_TRIANGLES = 4000
#: Most triangles kept in all; further meshes are left out (their links drawn as capsules).
MAX_TOTAL_TRIANGLES = 200_000
#: Most visual elements read.
MAX_VISUALS = 5000


@dataclass(frozen=True)
class Visual:
    """One visual of a link, in the link's frame.

    Attributes:
        link: The link.
        shape: ``box``, ``cylinder``, ``sphere``, ``capsule``, ``ellipsoid`` or ``mesh``.
        size: box: full extents (x, y, z); cylinder and capsule: (radius, length along z);
            sphere: (radius,); ellipsoid: radii (x, y, z) [m].
        placement: 4×4 placement of the shape in the link frame [m].
        vertices: (V, 3) mesh vertices in the shape's frame, scaled [m] (meshes only).
        faces: (F, 3) vertex indices of the mesh's triangles.
    """

    link: str
    shape: str
    size: tuple[float, ...]
    placement: np.ndarray
    vertices: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    faces: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=int))


@dataclass(frozen=True)
class Visuals:
    """The visuals of a model and what could not be read.

    Attributes:
        items: Every visual read.
        remarks: One line per visual left out (a mesh not found, refused, unreadable).
    """

    items: tuple[Visual, ...]
    remarks: tuple[str, ...]


def _cluster(vertices: np.ndarray, faces: np.ndarray, limit: int) -> tuple[np.ndarray, np.ndarray]:
    """Simplify a triangle mesh by vertex clustering until it has at most ``limit`` triangles."""
    if len(faces) <= limit:
        return vertices, faces
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    extent = float(np.max(high - low)) or 1.0
    cells = 64.0
    while True:
        cell = np.clip(np.floor((vertices - low) / (extent / cells)).astype(np.int64), 0, 1 << 20)
        keys = (cell[:, 0] << 42) | (cell[:, 1] << 21) | cell[:, 2]  # one integer per cell: a 1-D unique
        _, cluster, counts = np.unique(keys, return_inverse=True, return_counts=True)
        cluster = cluster.ravel()
        merged: np.ndarray = np.stack([np.bincount(cluster, weights=vertices[:, i], minlength=len(counts))
                                       for i in range(3)], axis=1) / counts[:, None]
        mapped = cluster[faces]
        keep = (mapped[:, 0] != mapped[:, 1]) & (mapped[:, 1] != mapped[:, 2]) & (mapped[:, 0] != mapped[:, 2])
        if keep.any():
            ordered = np.sort(mapped[keep], axis=1)
            n = np.int64(len(counts))
            _, first = np.unique((ordered[:, 0] * n + ordered[:, 1]) * n + ordered[:, 2], return_index=True)
            mapped = ordered[first]
        else:
            mapped = mapped[keep]
        if len(mapped) <= limit or cells <= 4:
            used, index = np.unique(mapped, return_inverse=True)
            return merged[used], index.reshape(-1, 3)
        cells *= 0.7


class _Reader:
    """Resolves and reads meshes, within the bounds, keeping remarks.

    Each file is read, decompressed and parsed once per :func:`read_visuals`, however many
    visuals refer to it (by its resolved path), and simplified once per scale.
    """

    def __init__(self, model_file: Path, roots: Sequence[str | Path]) -> None:
        self.folder = model_file.resolve().parent
        self.roots = [Path(r).resolve() for r in roots]
        self.remarks: list[str] = []
        self.triangles = 0
        self.bytes = 0
        self.visuals = 0
        self._parsed: dict[Path, tuple[np.ndarray, np.ndarray] | str] = {}
        self._simplified: dict[tuple[Path, bytes], tuple[np.ndarray, np.ndarray]] = {}

    def room(self, where: str) -> bool:
        """Whether one more visual may be built (a remark, once, when not)."""
        if self.visuals >= MAX_VISUALS:
            if self.visuals == MAX_VISUALS:
                self.remarks.append(f"{where}: and further visuals left out (at most {MAX_VISUALS:,} are drawn)")
                self.visuals += 1
            return False
        self.visuals += 1
        return True

    def locate(self, uri: str) -> Path | None:
        """The mesh file ``uri`` names, inside the allowed folders; ``None`` when there is none there.

        Each candidate is tested with :func:`urdf_ext._guard.confined` before it is looked
        for, so a file outside the allowed folders (``package://x//etc/passwd``, a link out)
        gets the answer of a missing one, whether it exists or not.
        """
        for scheme in ("package://", "model://"):
            if uri.startswith(scheme):
                package, _, rest = uri[len(scheme):].partition("/")
                for root in self.roots:
                    for base in (root if root.name == package else None, root / package):
                        if base is not None and _guard.confined(base / rest, self.roots) is not None \
                                and (base / rest).is_file():
                            return base / rest
                return None
        if uri.startswith("file://"):
            uri = uri[len("file://"):]
        path = Path(uri) if Path(uri).is_absolute() else self.folder / uri
        return path if _guard.confined(path, self.roots) is not None and path.is_file() else None

    def _parse(self, target: Path, shown: str) -> tuple[np.ndarray, np.ndarray] | str:
        """The file's vertices and faces, unscaled, or why it cannot be drawn (the tail of a remark).

        What trimesh logs while reading it is a remark of its own, beginning with ``shown``.
        """
        budget = min(MAX_MESH_BYTES, MAX_TOTAL_MESH_BYTES - self.bytes)
        if budget <= 0:
            return f" left out ({MAX_TOTAL_MESH_BYTES:,} bytes of meshes read already)"
        try:
            data = _guard.read_confined(target, self.roots, budget, "mesh")
        except _guard.FileRefused as err:
            if budget < MAX_MESH_BYTES and "limit" in err.reason:
                return f" left out ({MAX_TOTAL_MESH_BYTES:,} bytes of meshes read already)"
            return f": {err.reason}; drawn without it"
        try:
            unpacked = _unpack.unpack(data, target.name, budget)
        except _unpack.UnpackRefused as err:
            self.bytes += len(data)
            return f": {err.reason}; drawn without it"
        self.bytes += max(len(data), len(unpacked.data))
        del data
        try:
            import trimesh  # lazily: only drawings read meshes
        except ImportError:
            return " not read: meshes need trimesh (pip install 'mechscrew[view]')"
        try:
            with TrimeshLog() as log:
                loaded: Any = trimesh.load(io.BytesIO(unpacked.data), file_type=unpacked.file_type, force="mesh",
                                           process=False)
                vertices = np.asarray(loaded.vertices, dtype=np.float64)
                faces = np.asarray(loaded.faces, dtype=np.int64)
        except Exception as err:  # noqa: BLE001 - any reader failure is a remark, never a crash
            return f" cannot be read ({type(err).__name__}); drawn without it"
        if log.messages:
            more = f" (and {len(log.messages) - 1} more)" if len(log.messages) > 1 else ""
            self.remarks.append(f"{shown}: trimesh: {log.messages[0][:120]}{more}")
        if not len(faces) or faces.ndim != 2 or faces.shape[1] != 3 or vertices.ndim != 2 \
                or vertices.shape[1:] != (3,) or not np.all(np.isfinite(vertices)):
            return " has no usable triangles; drawn without it"
        if faces.min() < 0 or faces.max() >= len(vertices):
            return (f" has face indices outside its {len(vertices):,} vertices "
                    f"({int(faces.min())} to {int(faces.max())}); drawn without it")
        return vertices, faces

    def mesh(self, uri: str, scale: np.ndarray, where: str) -> tuple[np.ndarray, np.ndarray] | None:
        target = self.locate(uri)
        if target is None:
            self.remarks.append(f"{where}: mesh {uri} not found in the allowed folders (a file outside the allowed "
                                "folders is never read); drawn without it")
            return None
        if self.triangles >= MAX_TOTAL_TRIANGLES:
            self.remarks.append(f"{where}: mesh {uri} left out ({MAX_TOTAL_TRIANGLES:,} triangles drawn already)")
            return None
        shown = f"{where}: mesh {uri}"
        key = Path(os.path.abspath(target)).resolve()
        if key not in self._parsed:
            self._parsed[key] = self._parse(target, shown)
        parsed = self._parsed[key]
        if isinstance(parsed, str):
            self.remarks.append(f"{shown}{parsed}")
            return None
        simplified = (key, scale.tobytes())
        if simplified not in self._simplified:
            vertices, faces = parsed
            self._simplified[simplified] = _cluster(vertices * scale, faces, MAX_MESH_TRIANGLES)
        vertices, faces = self._simplified[simplified]
        self.triangles += len(faces)
        return vertices, faces


def _numbers(text: str | None, count: int, default: float = 1.0) -> np.ndarray | None:
    try:
        values = np.array([float(v) for v in (text or "").split()], dtype=float)
    except ValueError:
        return None
    if text is None or not text.strip():
        return np.full(count, default)
    if len(values) == 1 and count > 1:
        values = np.full(count, values[0])
    if len(values) != count or not np.all(np.isfinite(values)):
        return None
    return values


def _urdf_visuals(root: etree._Element, path: str, reader: _Reader) -> list[Visual]:
    out: list[Visual] = []
    for link in root.iter("link"):
        name = link.get("name") or ""
        for visual in link.findall("visual"):
            where = f"{path}:{visual.sourceline}: <link name=\"{name}\"> <visual>"
            if not reader.room(where):
                return out
            try:
                placement = _xml.origin(visual.find("origin"), path)
            except UrdfExtError:
                continue
            geometry = visual.find("geometry")
            shape = next((g for g in geometry if isinstance(g.tag, str)), None) if geometry is not None else None
            if shape is None:
                continue
            out.extend(_shape(name, str(shape.tag), shape, placement, where, reader, urdf=True))
    return out


def _shape(link: str, tag: str, element: etree._Element, placement: np.ndarray, where: str, reader: _Reader,
           urdf: bool) -> list[Visual]:
    """A URDF (attributes) or SDFormat (child elements) shape."""

    def value(key: str, count: int) -> np.ndarray | None:
        text = element.get(key) if urdf else (element.findtext(key) if element.find(key) is not None else None)
        return _numbers(text, count) if text is not None else None

    if tag == "box":
        size = value("size", 3)
        return [Visual(link, "box", tuple(size), placement)] if size is not None else []
    if tag in ("cylinder", "capsule"):
        radius, length = value("radius", 1), value("length", 1)
        if radius is None or length is None:
            return []
        return [Visual(link, tag, (float(radius[0]), float(length[0])), placement)]
    if tag == "sphere":
        radius = value("radius", 1)
        return [Visual(link, "sphere", (float(radius[0]),), placement)] if radius is not None else []
    if tag == "ellipsoid":
        radii = value("radii", 3)
        return [Visual(link, "ellipsoid", tuple(radii), placement)] if radii is not None else []
    if tag == "mesh":
        uri = element.get("filename") if urdf else element.findtext("uri")
        scale = _numbers(element.get("scale") if urdf else element.findtext("scale"), 3)
        if not uri or scale is None:
            return []
        mesh = reader.mesh(uri.strip(), scale, where)
        if mesh is None:
            return []
        return [Visual(link, "mesh", (), placement, mesh[0], mesh[1])]
    return []


def _sdf_pose(element: etree._Element | None) -> np.ndarray:
    out = np.eye(4)
    if element is None or element.get("relative_to"):
        return out
    values = _numbers(element.text, 6, 0.0)
    if values is None:
        return out
    if element.get("degrees") == "true":
        values[3:] = np.radians(values[3:])
    out[:3, :3] = _xml.rpy_matrix(values[3:])
    out[:3, 3] = values[:3]
    return out


def _sdf_visuals(root: etree._Element, path: str, reader: _Reader) -> list[Visual]:
    model = root.find("model")
    if model is None:
        world = root.find("world")
        model = world.find("model") if world is not None else None
    out: list[Visual] = []
    for link in model.findall("link") if model is not None else []:
        name = link.get("name") or ""
        for visual in link.findall("visual"):
            where = f"{path}:{visual.sourceline}: <link name=\"{name}\"> <visual>"
            if not reader.room(where):
                return out
            placement = _sdf_pose(visual.find("pose"))
            geometry = visual.find("geometry")
            shape = next((g for g in geometry if isinstance(g.tag, str)), None) if geometry is not None else None
            if shape is not None:
                out.extend(_shape(name, str(shape.tag), shape, placement, where, reader, urdf=False))
    return out


def _mjcf_visuals(root: etree._Element, file: Path, roots: Sequence[str | Path], reader: _Reader) -> list[Visual]:
    from ._mjcf_compile import compile_mjcf
    from ._mjcf_include import expand_includes
    from ._mjcf_tree import body_names, mujoco, quaternion_matrix

    expand_includes(root, file.parent, str(file), roots)
    m = compile_mjcf(root, str(file)).model
    names = body_names(m)
    kinds = {int(mujoco.mjtGeom.mjGEOM_BOX): "box", int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere",
             int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule", int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder",
             int(mujoco.mjtGeom.mjGEOM_ELLIPSOID): "ellipsoid"}
    out: list[Visual] = []
    for g in range(m.ngeom):
        body = int(m.geom_bodyid[g])
        shape = kinds.get(int(m.geom_type[g]))
        if body == 0 or shape is None or float(m.geom_rgba[g][3]) == 0.0:  # the world's, planes, stand-ins
            continue
        if not reader.room(f"{file}: <geom> {g}"):
            break
        size = np.asarray(m.geom_size[g], dtype=float)
        sizes = {"box": tuple(2 * size), "sphere": (float(size[0]),), "ellipsoid": tuple(size),
                 "capsule": (float(size[0]), 2 * float(size[1])), "cylinder": (float(size[0]), 2 * float(size[1]))}
        placement = np.eye(4)
        placement[:3, :3] = quaternion_matrix(m.geom_quat[g])
        placement[:3, 3] = m.geom_pos[g]
        out.append(Visual(names[body], shape, sizes[shape], placement))
    return out


def read_visuals(model: ClosedLoopModel, policy: InputPolicy | None = None,
                 extra_roots: Sequence[str | Path] = (), **xacro_args: str) -> Visuals:
    """The visuals of ``model``, read from its source file (never raises on a bad visual).

    Args:
        model: A model loaded from a file.
        policy: The package folders the model was loaded with (meshes are read there).
        extra_roots: Further folders meshes may come from (an installed robot's data).
        xacro_args: The xacro arguments it was loaded with.
    """
    file = Path(model.file or model.source)
    if not file.is_file():
        return Visuals((), ())
    policy = policy or InputPolicy()
    roots = [*policy.roots(file), *(str(Path(r).resolve()) for r in extra_roots)]
    reader = _Reader(file, roots)
    try:
        if file.name.endswith((".xacro", ".urdf.xacro")):
            root = _xml.parse_bytes(expansion(file, xacro_args, policy).data, f"{file} (after xacro)")
        else:
            root = _xml.parse_file(file)
        tag = _xml.local_name(root)
        if tag == "mujoco":
            items = _mjcf_visuals(root, file, roots, reader)
        elif tag == "sdf":
            items = _sdf_visuals(root, str(file), reader)
        else:
            items = _urdf_visuals(root, str(file), reader)
    except UrdfExtError as err:
        return Visuals((), (f"{file}: visuals not read ({err})",))
    return Visuals(tuple(items), tuple(reader.remarks))
