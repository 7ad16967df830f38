"""Mesh mutations: a small STL, OBJ or PLY mutated, with bad face indices, or packed in a container
(zip, 3mf, zae, bz2, gz, nested zip), some of them decompression bombs; and a URDF that loads the mesh.

Split from :mod:`tests.fuzz.mutators`; like those operators, every one takes a :class:`random.Random`
and reads neither the clock nor global state.
"""

from __future__ import annotations

import io
import random

from .mutators import mutate_bytes

__all__ = ["mesh_robot", "mutate_mesh"]

# -- meshes -------------------------------------------------------------------------------

_ZEROS: list[bytes] = []


def _base_mesh(kind: str) -> bytes:
    """A tetrahedron as an ASCII STL, OBJ or PLY file."""
    points = ((0.0, 0.0, 0.0), (0.1, 0.0, 0.0), (0.0, 0.1, 0.0), (0.0, 0.0, 0.1))
    faces = ((0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3))
    if kind == "obj":
        return ("".join(f"v {x} {y} {z}\n" for x, y, z in points)
                + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces)).encode()
    if kind == "ply":
        head = (f"ply\nformat ascii 1.0\nelement vertex {len(points)}\nproperty float x\nproperty float y\n"
                f"property float z\nelement face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
        return (head + "".join(f"{x} {y} {z}\n" for x, y, z in points)
                + "".join(f"3 {a} {b} {c}\n" for a, b, c in faces)).encode()
    facets = "".join("facet normal 0 0 0\nouter loop\n" + "".join(
        f"vertex {points[i][0]} {points[i][1]} {points[i][2]}\n" for i in face) + "endloop\nendfacet\n"
        for face in faces)
    return f"solid t\n{facets}endsolid t\n".encode()


def _bad_indices(data: bytes, kind: str, rng: random.Random) -> bytes:
    """Face indices out of range or negative, in a mesh with many faces."""
    count = rng.choice((4, 5000))
    bad = rng.choice((-7, 10**6, 2**31 - 1))
    if kind == "obj":
        return data + "".join(f"f 1 2 {bad}\n" for _ in range(count)).encode()
    if kind == "ply":
        text = data.decode().replace("element face 4", f"element face {4 + count}")
        return (text + "".join(f"3 0 1 {bad}\n" for _ in range(count))).encode()
    return data


def mutate_mesh(rng: random.Random) -> tuple[str, bytes]:
    """A mesh file (its name and bytes): a small one mutated, with bad face indices, or packed in
    a container (zip, 3mf, bz2, gz), some of them decompression bombs."""
    import bz2
    import gzip
    import zipfile

    kind = rng.choice(("stl", "obj", "ply"))
    data = _base_mesh(kind)
    roll = rng.random()
    if roll < 0.35:
        return f"mesh.{kind}", mutate_bytes(data, rng)
    if roll < 0.55:
        return f"mesh.{kind}", _bad_indices(data, kind, rng)
    if not _ZEROS:
        _ZEROS.append(b"\0" * (48 * 2**20))  # more than any mesh limit, once
    payload = _ZEROS[0] if rng.random() < 0.4 else data
    container = rng.choice(("zip", "3mf", "zae", "bz2", "gz", "nested"))
    if container in ("bz2", "gz"):
        packed = bz2.compress(payload, 1) if container == "bz2" else gzip.compress(payload, 1, mtime=0)
        return f"mesh.{kind}.{container}", packed
    def entry(name: str) -> zipfile.ZipInfo:  # a fixed date: the same seed gives the same bytes
        info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
        info.compress_type = zipfile.ZIP_DEFLATED
        return info

    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        if container == "nested":
            inner = io.BytesIO()
            with zipfile.ZipFile(inner, "w", zipfile.ZIP_DEFLATED) as nested:
                nested.writestr(entry(f"mesh.{kind}"), payload)
            archive.writestr(entry("inner.zip"), inner.getvalue())
        else:
            for k in range(rng.choice((1, 1, 300))):
                archive.writestr(entry(f"m{k}.{kind}"), payload if k == 0 else data)
    return (f"mesh.{container}" if container != "nested" else "mesh.zip"), buffer.getvalue()


_MESH_LINK = ('<robot name="meshy"><link name="base"/><link name="arm"><visual><geometry><mesh filename="{name}"'
              ' scale="{scale}"/></geometry></visual></link><joint name="j" type="revolute"><parent link="base"/>'
              '<child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'
              '</joint></robot>')


def mesh_robot(name: str, rng: random.Random) -> bytes:
    """A URDF whose one visual is the mesh file ``name``, at a plain or a special scale."""
    scale = rng.choice(("1 1 1", "1 1 1", "0.001 0.001 0.001", "1e308 1 1", "0 0 0", "nan 1 1"))
    return _MESH_LINK.format(name=name, scale=scale).encode()
