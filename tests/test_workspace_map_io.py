"""Workspace-map files: Parquet read with pyarrow itself, NPZ members memory-mapped, refusals in one line."""

from __future__ import annotations

import importlib.util
import io
import json
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import urdf_ext
from mechscrew.analysis.map import files as workspace_map_io
from mechscrew.analysis.map.workspace import CLASSES, SCHEMA, read_map, workspace_map
from mechscrew.cli.main import main
from mechscrew.exceptions import OutputError

pq = pytest.importorskip("pyarrow.parquet")

MODELS = Path(__file__).resolve().parent.parent / "models"
KEYS = ("values", "q", "closed", "net_freedom", "redundant_constraints", "idle", "locked_remaining", "rank",
        "distance", "code", "residual")


@pytest.fixture(scope="module")
def tsai() -> urdf_ext.ClosedLoopModel:
    return urdf_ext.load(MODELS / "tsai_3upu_base_plane.urdf")


GRID = {"UA0_r0": np.linspace(-0.25, 0.25, 5), "P0": np.linspace(-0.125, 0.125, 3)}


def test_parquet_holds_one_row_a_configuration_in_row_groups(tsai: urdf_ext.ClosedLoopModel, tmp_path: Path,
                                                             monkeypatch: pytest.MonkeyPatch) -> None:
    """Read with pyarrow itself: a column per driven joint, q as one fixed-size list of nq floats,
    the counts, the class as a dictionary column, the metadata as JSON; 4 rows a row group."""
    monkeypatch.setattr(workspace_map_io, "ROW_GROUP", 4)
    whole = workspace_map(tsai, GRID)
    written = workspace_map(tsai, GRID, output=tmp_path / "m.parquet")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.parquet"]  # no temporary file left
    handle = pq.ParquetFile(tmp_path / "m.parquet")
    assert handle.metadata.num_rows == 15 and handle.metadata.num_row_groups == 4
    assert [handle.metadata.row_group(i).num_rows for i in range(4)] == [4, 4, 4, 3]
    table = handle.read()
    assert table.column_names == ["UA0_r0", "P0", "q", "closed", "net_freedom", "redundant_constraints", "idle",
                                  "locked_remaining", "rank", "distance", "code", "class", "residual"]
    assert str(table.schema.field("q").type) == "fixed_size_list<element: double>[11]"
    assert str(table.schema.field("class").type) == "dictionary<values=string, indices=int8, ordered=0>"
    assert np.array_equal(table["UA0_r0"].to_numpy(), np.repeat(GRID["UA0_r0"], 3))
    assert np.array_equal(table["P0"].to_numpy(), np.tile(GRID["P0"], 5))
    q = np.array(table["q"].to_pylist())
    assert q.shape == (15, 11) and np.array_equal(q, whole.q)
    assert np.array_equal(table["net_freedom"].to_numpy(), whole.net_freedom)
    assert np.array_equal(table["net_freedom"].to_numpy()[6:9], [4, 4, 4])  # UA0_r0 = 0: the base plane
    assert table["class"].to_pylist() == [CLASSES[c] for c in whole.code]
    assert table["class"].to_pylist()[6:9] == ["constraint singular"] * 3
    assert np.array_equal(table["distance"].to_numpy(), whole.distance, equal_nan=True)
    meta = json.loads(table.schema.metadata[b"mechscrew"])
    assert meta["schema"] == SCHEMA and meta["model"] == "tsai_3upu_base_plane" and meta["driven"] == ["UA0_r0", "P0"]
    assert meta["shape"] == [5, 3] and meta["scattered"] is False and meta["actuated"] == ["UA0_r0", "P0"]
    assert meta["generic"] == {"net_freedom": 3, "redundant_constraints": 0, "idle": 0, "locked_remaining": 1}
    assert meta["tolerance"] == {"angle": 1e-9, "length": None} and meta["class_names"] == list(CLASSES)
    for key in KEYS:  # and read_map gives the map in memory back
        assert np.array_equal(getattr(written, key), getattr(whole, key), equal_nan=True), key
    assert written.generic == whole.generic and written.shape == (5, 3) and written.driven == whole.driven


def test_npz_and_parquet_of_scattered_samples_read_back_alike(tsai: urdf_ext.ClosedLoopModel, tmp_path: Path) -> None:
    samples = {"UA0_r0": np.array([0.25, -0.25, 0.0]), "P0": np.array([0.0, 0.1, 0.1])}
    a = workspace_map(tsai, samples=samples, output=tmp_path / "m.npz")
    b = workspace_map(tsai, samples=samples, output=tmp_path / "m.parquet")
    assert a.scattered and b.scattered and b.shape == (3,) and b.code.tolist() == [0, 0, 2]
    for key in KEYS:
        assert np.array_equal(getattr(a, key), getattr(b, key), equal_nan=True), key
    members = workspace_map_io.npz_members(tmp_path / "m.npz")  # memory-mapped at their offsets in the zip
    assert isinstance(members["q"], np.memmap) and np.array_equal(members["q"], a.q)
    assert str(members["schema"]) == SCHEMA and members["driven"].tolist() == ["UA0_r0", "P0"]


def test_an_existing_file_is_replaced(tsai: urdf_ext.ClosedLoopModel, tmp_path: Path) -> None:
    target = tmp_path / "m.parquet"
    target.write_bytes(b"old")
    workspace_map(tsai, {"UA0_r0": np.array([0.0, 0.1]), "P0": np.array([0.0])}, output=target)
    assert pq.ParquetFile(target).metadata.num_rows == 2 and sorted(p.name for p in tmp_path.iterdir()) == ["m.parquet"]


def test_files_that_are_not_maps_are_refused_in_one_line(tmp_path: Path) -> None:
    import pyarrow as pa

    pq.write_table(pa.table({"x": [1, 2]}), tmp_path / "other.parquet")
    np.savez(tmp_path / "other.npz", x=np.arange(3))
    (tmp_path / "junk.parquet").write_bytes(b"not parquet at all")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    for name in ("other.parquet", "other.npz", "junk.parquet", "junk.npz", "m.csv"):
        with pytest.raises(OutputError) as err:
            read_map(tmp_path / name)
        assert "\n" not in str(err.value) and name in str(err.value)
    with pytest.raises(OutputError, match=r"\.npz or \.parquet"):
        read_map(tmp_path / "m.csv")


def test_parquet_without_pyarrow_names_the_extra(tsai: urdf_ext.ClosedLoopModel, tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    with pytest.raises(OutputError, match=r"mechscrew\[parquet\]"):
        workspace_map(tsai, GRID, output=tmp_path / "m.parquet")
    assert main(["map", str(MODELS / "four_bar.urdf"), "--grid", "O=0:1:3", "-o", str(tmp_path / "m.parquet")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "mechscrew[parquet]" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_cli_writes_parquet_and_refuses_other_suffixes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "m.parquet"
    assert main(["map", str(MODELS / "four_bar.urdf"), "--grid", "O=-0.5:0.5:5", "-o", str(out)]) == 0
    assert pq.read_table(out)["O"].to_pylist() == [-0.5, -0.25, 0.0, 0.25, 0.5]
    capsys.readouterr()
    assert main(["map", str(MODELS / "four_bar.urdf"), "--grid", "O=-0.5:0.5:5", "-o", str(tmp_path / "m.csv")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and ".npz" in err and ".parquet" in err


def _damaged(tmp_path: Path, change: str) -> Path:
    """A four-bar map's NPZ rewritten with one member changed as ``change`` says."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    good = tmp_path / "good.npz"
    workspace_map(model, {"O": np.linspace(0.0, 0.3, 6)}, output=good)
    with np.load(good) as data:
        members = {name: data[name] for name in data.files}
    if change == "no tolerance":
        del members["tolerance"]
    elif change == "short generic":
        members["generic"] = members["generic"][:2]
    elif change == "q rows":
        members["q"] = members["q"][:2]
    elif change == "code out of range":
        members["code"] = np.full_like(members["code"], 99)
    elif change == "shape":
        members["shape"] = np.array([7], dtype=np.int64)
    elif change == "values shape":
        members["values"] = members["values"][:, 0]
    path = tmp_path / "bad.npz"
    np.savez(path, **members)  # stored, not compressed, as mechscrew writes them
    return path


@pytest.mark.parametrize("change", ["no tolerance", "short generic", "q rows", "code out of range", "shape",
                                    "values shape"])
def test_a_damaged_map_is_refused_in_one_line(tmp_path: Path, change: str) -> None:
    path = _damaged(tmp_path, change)
    for lazy in (False, True):
        with pytest.raises(OutputError) as caught:
            read_map(path, lazy=lazy)  # type: ignore[call-overload]
        assert "\n" not in str(caught.value) and str(path) in str(caught.value)


def test_a_member_longer_in_its_header_than_in_the_file_is_refused(tmp_path: Path) -> None:
    """A stored q.npy whose header claims 10¹² rows over 48 bytes of data is not believed (nothing
    is allocated for it), eagerly or lazily."""
    with np.load(_damaged(tmp_path, "none")) as data:
        members = {name: data[name] for name in data.files}
    text = "{'descr': '<f8', 'fortran_order': False, 'shape': (1000000000000, 3), }"
    text += " " * (63 - (10 + len(text)) % 64) + "\n"
    header = b"\x93NUMPY\x01\x00" + len(text).to_bytes(2, "little") + text.encode()
    path = tmp_path / "huge.npz"
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_STORED) as archive:
        for name, array in members.items():
            if name == "q":
                archive.writestr("q.npy", header + bytes(48))
                continue
            buffer = io.BytesIO()
            np.save(buffer, array)
            archive.writestr(f"{name}.npy", buffer.getvalue())
    for lazy in (False, True):
        with pytest.raises(OutputError, match="shorter than its header says"):
            read_map(path, lazy=lazy)  # type: ignore[call-overload]


def test_a_map_read_back_is_mapped_from_the_file_not_copied(tmp_path: Path) -> None:
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    result = workspace_map(model, {"O": np.linspace(0.0, 0.3, 6)}, output=tmp_path / "m.npz")
    for column in (result.q, result.values, result.code, result.net_freedom, result.distance):
        assert isinstance(column.base, np.memmap) or isinstance(column, np.memmap)
        assert not column.flags.writeable


def test_open_poses_are_written_and_read_back_in_both_formats(tmp_path: Path) -> None:
    """A four-bar mapped as given: its open cells keep closed false, counts −1, their residual and the
    class 'open as given' in either file, as Parquet readers see them."""
    model = urdf_ext.load(MODELS / "four_bar.urdf")
    grid = {"O": np.linspace(-1.0, 1.0, 5)}
    whole = workspace_map(model, grid, close=False)
    assert whole.closed.tolist() == [False, False, True, False, False]
    for suffix in (".npz", ".parquet"):
        written = workspace_map(model, grid, close=False, output=tmp_path / f"m{suffix}")
        for key in KEYS:
            assert np.array_equal(getattr(written, key), getattr(whole, key), equal_nan=True), (suffix, key)
    table = pq.read_table(tmp_path / "m.parquet")
    assert table["class"].to_pylist() == ["open as given"] * 2 + ["generic"] + ["open as given"] * 2
    assert table["residual"].to_numpy().tolist() == whole.residual.tolist() and whole.residual[0] > 0.5
    assert table["net_freedom"].to_pylist() == [-1, -1, 1, -1, -1]


def test_a_file_written_before_the_residual_column_reads_it_as_nan(tsai: urdf_ext.ClosedLoopModel,
                                                                  tmp_path: Path) -> None:
    """Columns are only added: an NPZ without the residual member, or a Parquet file without the column
    (as written before it), reads back whole, its residual NaN, in memory and lazily."""
    whole = workspace_map(tsai, GRID)
    assert np.all(whole.residual < 1e-9)
    workspace_map(tsai, GRID, output=tmp_path / "new.npz")
    with zipfile.ZipFile(tmp_path / "new.npz") as source, \
            zipfile.ZipFile(tmp_path / "old.npz", "w", compression=zipfile.ZIP_STORED) as target:
        for info in source.infolist():
            if info.filename != "residual.npy":
                target.writestr(info, source.read(info))
    workspace_map(tsai, GRID, output=tmp_path / "new.parquet")
    table = pq.read_table(tmp_path / "new.parquet")
    pq.write_table(table.drop_columns(["residual"]), tmp_path / "old.parquet")
    for name in ("old.npz", "old.parquet"):
        old = read_map(tmp_path / name)
        assert np.all(np.isnan(old.residual)) and old.residual.shape == (15,), name
        for key in KEYS:
            if key != "residual":
                assert np.array_equal(getattr(old, key), getattr(whole, key), equal_nan=True), (name, key)
        if importlib.util.find_spec("dask") is not None:
            lazy = read_map(tmp_path / name, lazy=True)
            assert np.all(np.isnan(lazy.residual.compute())) and lazy.counts() == whole.counts(), name


# --- hostile map files (issue 25) -------------------------------------------------------


def _repeated(tmp_path: Path, tsai: urdf_ext.ClosedLoopModel, rows: int, group: int | None = None) -> Path:
    """A Parquet map of ``rows`` copies of one row, compressed (20,000,000 of them fit in 0.8 MB)."""
    import pyarrow as pa

    workspace_map(tsai, GRID, output=tmp_path / "one.parquet")
    table = pq.read_table(tmp_path / "one.parquet").slice(0, 1)
    meta = json.loads(table.schema.metadata[b"mechscrew"])
    meta["shape"], meta["scattered"] = [rows], True
    schema = table.schema.with_metadata({b"mechscrew": json.dumps(meta).encode()})
    index = pa.array(np.zeros(rows, dtype=np.int64))
    big = pa.Table.from_arrays([table.column(i).combine_chunks().take(index) for i in range(table.num_columns)],
                               schema=schema)
    path = tmp_path / "big.parquet"
    pq.write_table(big, path, row_group_size=group or rows, compression="zstd")
    return path


def test_a_parquet_map_too_big_to_read_eagerly_is_refused(tsai: urdf_ext.ClosedLoopModel, tmp_path: Path,
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    """The row count and the schema's widths bound what an eager read would allocate (a 0.8 MB
    file expanded to 20,000,000 rows, 1.7 GB): refused before reading, with the lazy read as the
    fix; lazily, no row group may exceed the bound either (the bound lowered here to 100 kB)."""
    monkeypatch.setattr(workspace_map_io, "MAX_READ_BYTES", 100_000)
    path = _repeated(tmp_path, tsai, 2000)  # 2,000 rows of 142 bytes (two driven joints, nq = 11): 284 kB
    with pytest.raises(OutputError, match=r"has 2,000 rows, 284,000 bytes once read, more than 100,000 read at "
                                          r"once; read it lazily: read_map\(path, lazy=True\)"):
        read_map(path)
    if importlib.util.find_spec("dask") is not None:
        with pytest.raises(OutputError, match="has a row group of 2,000 rows"):
            read_map(path, lazy=True)
        path = _repeated(tmp_path, tsai, 2000, group=500)
        assert len(read_map(path, lazy=True)) == 2000


@pytest.mark.parametrize("lazy", [False, True])
def test_deeply_nested_map_metadata_is_one_line(tmp_path: Path, lazy: bool) -> None:
    """JSON nested 100,000 deep raised a builtin RecursionError in both modes."""
    if lazy:
        pytest.importorskip("dask")
    workspace_map(urdf_ext.load(MODELS / "four_bar.urdf"), {"O": np.linspace(0, 1, 3)},
                  output=tmp_path / "m.parquet")
    table = pq.read_table(tmp_path / "m.parquet")
    for raw in ('{"schema": "mechscrew.map/1", "driven": ' + "[" * 100_000 + "]" * 100_000 + "}",
                json.dumps({"schema": "mechscrew.map/1", "x": "y" * (2 << 20)})):
        pq.write_table(table.replace_schema_metadata({b"mechscrew": raw.encode()}), tmp_path / "deep.parquet")
        with pytest.raises(OutputError) as caught:
            read_map(tmp_path / "deep.parquet", lazy=lazy)
        assert "deep.parquet" in str(caught.value) and "\n" not in str(caught.value)
