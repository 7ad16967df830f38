"""Link geometry read for drawing: shapes, placements, meshes confined and bounded."""

from __future__ import annotations

import bz2
import gzip
import io
import zipfile
from pathlib import Path

import numpy as np
import pytest
import trimesh

import urdf_ext
from urdf_ext import visuals as visuals_module
from urdf_ext.visuals import MAX_MESH_TRIANGLES, read_visuals

from .conftest import MODELS

_LINK = '<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>'


def _arm(tmp_path: Path, visual: str, name: str = "arm.urdf") -> urdf_ext.ClosedLoopModel:
    text = f"""<robot name="arm"><link name="base">{_LINK}</link>
      <link name="arm">{_LINK}<visual><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
        <geometry>{visual}</geometry></visual></link>
      <joint name="pin" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""
    path = tmp_path / name
    path.write_text(text)
    return urdf_ext.load(path)


def test_urdf_primitive_with_its_origin(tmp_path: Path) -> None:
    found = read_visuals(_arm(tmp_path, '<cylinder radius="0.05" length="1"/>'))
    (visual,) = found.items
    assert (visual.link, visual.shape, visual.size) == ("arm", "cylinder", (0.05, 1.0))
    assert np.allclose(visual.placement[:3, 3], [0.5, 0.0, 0.0])
    assert np.allclose(visual.placement[:3, 2], [1.0, 0.0, 0.0], atol=1e-12)  # the cylinder's z along x


def _stl(path: Path, subdivisions: int = 1) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0).export(path)


def test_mesh_by_package_uri_is_read_and_scaled(tmp_path: Path) -> None:
    _stl(tmp_path / "pkg" / "meshes" / "ball.stl")
    model = _arm(tmp_path / "pkg", '<mesh filename="package://pkg/meshes/ball.stl" scale="0.1 0.1 0.1"/>') \
        if (tmp_path / "pkg").is_dir() else None
    assert model is not None
    found = read_visuals(model, urdf_ext.InputPolicy(package_paths={"pkg": str(tmp_path / "pkg")}))
    (visual,) = found.items
    assert visual.shape == "mesh" and len(visual.faces) == 80  # an icosphere of 1 subdivision
    assert np.allclose(np.linalg.norm(visual.vertices, axis=1), 0.1)


def test_mesh_outside_the_allowed_folders_is_left_out(tmp_path: Path) -> None:
    _stl(tmp_path / "elsewhere" / "ball.stl")
    (tmp_path / "model").mkdir()
    model = _arm(tmp_path / "model", f'<mesh filename="{tmp_path / "elsewhere" / "ball.stl"}"/>')
    found = read_visuals(model)
    assert found.items == () and len(found.remarks) == 1 and "outside the allowed folders" in found.remarks[0]


def test_missing_and_unreadable_meshes_are_remarks(tmp_path: Path) -> None:
    (tmp_path / "bad.stl").write_bytes(b"solid nothing\nthis is not a mesh")
    for visual, needle in (('<mesh filename="package://nowhere/a.stl"/>', "not found"),
                           ('<mesh filename="bad.stl"/>', "")):
        found = read_visuals(_arm(tmp_path, visual))
        assert found.items == () and len(found.remarks) == 1 and needle in found.remarks[0]


def test_big_meshes_are_simplified(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """An icosphere of 20,480 triangles is clustered down to the bound, still a sphere."""
    _stl(tmp_path / "big.stl", subdivisions=5)
    found = read_visuals(_arm(tmp_path, '<mesh filename="big.stl"/>'))
    (visual,) = found.items
    assert 0 < len(visual.faces) <= MAX_MESH_TRIANGLES
    radii = np.linalg.norm(visual.vertices, axis=1)
    assert np.all(np.abs(radii - 1.0) < 0.05)
    monkeypatch.setattr(visuals_module, "MAX_TOTAL_TRIANGLES", 0)
    assert read_visuals(_arm(tmp_path, '<mesh filename="big.stl"/>')).items == ()


def test_mjcf_geoms_in_their_bodies(tmp_path: Path) -> None:
    """MuJoCo's compiled geoms: a capsule from fromto (size: radius, full length), a box's full
    extents; mesh geoms (stand-ins once the assets are stripped) are left out."""
    path = tmp_path / "m.xml"
    path.write_text("""<mujoco><asset><mesh name="m" file="missing.stl"/></asset><worldbody>
      <body name="arm"><joint name="pin" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 0 1 0 0" size="0.05"/><geom type="box" size="0.1 0.2 0.3" pos="1 0 0"/>
        <geom type="mesh" mesh="m"/></body></worldbody></mujoco>""")
    found = read_visuals(urdf_ext.load(path))
    shapes = {v.shape: v for v in found.items}
    assert set(shapes) == {"capsule", "box"}
    assert shapes["capsule"].size == pytest.approx((0.05, 1.0))
    assert np.allclose(shapes["capsule"].placement[:3, 3], [0.5, 0.0, 0.0])
    assert shapes["box"].size == pytest.approx((0.2, 0.4, 0.6))


def test_sdf_visuals(tmp_path: Path) -> None:
    path = tmp_path / "m.sdf"
    path.write_text("""<sdf version="1.9"><model name="m"><link name="base"/>
      <link name="arm"><visual name="v"><pose>0 0 1 0 0 0</pose><geometry><box><size>1 2 3</size></box></geometry>
      </visual></link>
      <joint name="pin" type="revolute"><parent>base</parent><child>arm</child><axis><xyz>0 0 1</xyz></axis></joint>
      <joint name="fix" type="fixed"><parent>world</parent><child>base</child></joint></model></sdf>""")
    (visual,) = read_visuals(urdf_ext.load(path)).items
    assert (visual.link, visual.shape, visual.size) == ("arm", "box", (1.0, 2.0, 3.0))
    assert np.allclose(visual.placement[:3, 3], [0.0, 0.0, 1.0])


def test_bundled_models_have_no_visuals() -> None:
    assert read_visuals(urdf_ext.load(MODELS / "four_bar.urdf")).items == ()


def _ply(faces: list[tuple[int, int, int]], header: str = "") -> bytes:
    vertices = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
    lines = ["ply", "format ascii 1.0", *([header] if header else []), f"element vertex {len(vertices)}",
             "property float x", "property float y", "property float z", f"element face {len(faces)}",
             "property list uchar int vertex_indices", "end_header"]
    lines += [" ".join(str(c) for c in v) for v in vertices] + [f"3 {a} {b} {c}" for a, b, c in faces]
    return ("\n".join(lines) + "\n").encode()


@pytest.mark.parametrize("bad", [(0, 1, 99), (0, -1, 2)], ids=["beyond", "negative"])
def test_face_indices_outside_the_vertices_are_a_remark(tmp_path: Path, bad: tuple[int, int, int]) -> None:
    """More than MAX_MESH_TRIANGLES faces goes to clustering, where such an index was an IndexError."""
    faces = [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)] * (MAX_MESH_TRIANGLES // 4) + [bad]
    (tmp_path / "bad.ply").write_bytes(_ply(faces))
    found = read_visuals(_arm(tmp_path, '<mesh filename="bad.ply"/>'))
    assert found.items == ()
    (remark,) = found.remarks
    assert "bad.ply has face indices outside its 4 vertices" in remark and "drawn without it" in remark


def test_trimeshs_logged_traceback_is_one_remark(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """trimesh logs 'unable to load image!' with a traceback for a PLY's texture it cannot open,
    then reads the mesh: the mesh is drawn, and the log is one remark, not stderr."""
    (tmp_path / "tex.ply").write_bytes(_ply([(0, 1, 2)], header="comment TextureFile tex.png"))
    found = read_visuals(_arm(tmp_path, '<mesh filename="tex.ply"/>'))
    (visual,) = found.items
    assert len(visual.faces) == 1
    (remark,) = found.remarks
    assert "tex.ply: trimesh: unable to load image!" in remark
    assert capsys.readouterr().err == ""


# --- bounds on what meshes cost (issue 25) ----------------------------------------------

_FACET = b"facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"


def _zip(path: Path, members: dict[str, bytes]) -> None:
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as archive:
        for name, data in members.items():
            archive.writestr(name, data)


@pytest.mark.parametrize("name", ["bomb.zip", "bomb.3mf", "bomb.zae", "bomb.stl.bz2", "bomb.stl.gz"])
def test_compressed_meshes_are_bounded_once_decompressed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                         name: str) -> None:
    """A few kilobytes that expand past the mesh limit (here lowered to 1 MiB; the 1.5 MB zip of
    the issue reached 3.9 GB in 46 s): decompression stops at the limit, and the mesh is a remark."""
    monkeypatch.setattr(visuals_module, "MAX_MESH_BYTES", 1 << 20)
    body = b"solid a\n" + _FACET * 40_000 + b"endsolid a\n"  # 3.4 MB of ASCII STL
    if name.endswith(".bz2"):
        (tmp_path / name).write_bytes(bz2.compress(body, 9))
    elif name.endswith(".gz"):
        (tmp_path / name).write_bytes(gzip.compress(body, 9))
    else:
        _zip(tmp_path / name, {"a.stl": body})
    assert (tmp_path / name).stat().st_size < 100_000
    found = read_visuals(_arm(tmp_path, f'<mesh filename="{name}"/>'))
    assert found.items == ()
    (remark,) = found.remarks
    assert name in remark and "expands to more than 1,048,576 bytes" in remark


@pytest.mark.parametrize("name", ["ball.zip", "ball.3mf", "ball.stl.bz2", "ball.stl.gz"])
def test_small_compressed_meshes_are_read(tmp_path: Path, name: str) -> None:
    ball = trimesh.creation.icosphere(subdivisions=1)
    stl = ball.export(file_type="stl")
    data = {"ball.zip": lambda: None, "ball.3mf": lambda: ball.export(file_type="3mf"),
            "ball.stl.bz2": lambda: bz2.compress(stl), "ball.stl.gz": lambda: gzip.compress(stl)}[name]()
    if data is None:
        _zip(tmp_path / name, {"ball.stl": stl})
    else:
        (tmp_path / name).write_bytes(data)
    found = read_visuals(_arm(tmp_path, f'<mesh filename="{name}"/>'))
    (visual,) = found.items
    assert len(visual.faces) == 80 and found.remarks == ()


def test_an_archive_in_an_archive_is_refused(tmp_path: Path) -> None:
    inner = io.BytesIO()
    with zipfile.ZipFile(inner, "w") as archive:
        archive.writestr("ball.stl", trimesh.creation.icosphere(subdivisions=1).export(file_type="stl"))
    _zip(tmp_path / "outer.zip", {"inner.zip": inner.getvalue()})
    found = read_visuals(_arm(tmp_path, '<mesh filename="outer.zip"/>'))
    assert found.items == () and "holds another archive (inner.zip)" in found.remarks[0]


def test_each_mesh_file_is_read_once(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Five visuals on one file (the issue's 30 MB STL took 142 s, read five times): one read,
    one parse, one simplification; the five visuals are the same mesh."""
    _stl(tmp_path / "ball.stl", subdivisions=5)
    reads: list[object] = []
    real = trimesh.load
    monkeypatch.setattr(trimesh, "load", lambda *a, **k: reads.append(a) or real(*a, **k))
    visual = '<mesh filename="ball.stl"/></geometry></visual><visual><geometry>'
    found = read_visuals(_arm(tmp_path, visual * 4 + '<mesh filename="./ball.stl"/>'))
    assert len(found.items) == 5 and len(reads) == 1
    assert all(v.faces is found.items[0].faces for v in found.items)


def test_mesh_bytes_are_bounded_in_all(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    _stl(tmp_path / "a.stl", subdivisions=2)
    _stl(tmp_path / "b.stl", subdivisions=2)
    size = (tmp_path / "a.stl").stat().st_size
    monkeypatch.setattr(visuals_module, "MAX_TOTAL_MESH_BYTES", size + size // 2)
    visual = '<mesh filename="a.stl"/></geometry></visual><visual><geometry><mesh filename="b.stl"/>'
    found = read_visuals(_arm(tmp_path, visual))
    assert len(found.items) == 1
    (remark,) = found.remarks
    assert "b.stl left out" in remark and "bytes of meshes read already" in remark


def test_visuals_are_bounded_before_they_are_built(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """600,000 boxes took 1.5 GB because the bound was applied to the built list: no more
    than the bound is ever built, and one remark says the rest is left out."""
    monkeypatch.setattr(visuals_module, "MAX_VISUALS", 10)
    built: list[object] = []
    real = visuals_module.Visual
    monkeypatch.setattr(visuals_module, "Visual", lambda *a, **k: built.append(a) or real(*a, **k))
    box = '<box size="1 1 1"/></geometry></visual><visual><geometry>'
    found = read_visuals(_arm(tmp_path, box * 49 + '<box size="1 1 1"/>'))
    assert len(found.items) == 10 and len(built) == 10
    (remark,) = found.remarks
    assert "further visuals left out (at most 10 are drawn)" in remark


def test_a_zip_under_another_name_is_bounded_too(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """pycollada opens a ``.dae`` whose bytes are a ZIP archive as one: bounded as an archive."""
    monkeypatch.setattr(visuals_module, "MAX_MESH_BYTES", 1 << 20)
    _zip(tmp_path / "bomb.dae", {"a.dae": b"<COLLADA>" + b" " * (3 << 20) + b"</COLLADA>"})
    found = read_visuals(_arm(tmp_path, '<mesh filename="bomb.dae"/>'))
    assert found.items == () and "expands to more than 1,048,576 bytes" in found.remarks[0]
