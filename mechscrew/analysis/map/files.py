"""Workspace-map files: NPZ and Parquet, written from the memory-mapped columns and read back.

Two formats, chosen by the suffix (:data:`FORMATS`):

- **NPZ** (``.npz``): one stored (uncompressed) ``.npy`` member per column and per metadata
  item; :func:`npz_members` memory-maps the members at their offset in the zip, so a map
  larger than memory can be read lazily.
- **Parquet** (``.parquet``, needs pyarrow: the ``parquet`` extra): one row per
  configuration and one column per driven joint (named after it, [rad or m]), ``q`` the
  closed configuration as one fixed-size list of nq floats (a polars ``Array``, a pandas
  column of arrays), ``closed``, the counts (``net_freedom``, ``redundant_constraints``,
  ``idle``, ``locked_remaining``, ``rank``, int32), ``distance`` [rad, lengths / L],
  ``code`` (int8), ``class`` (the class name, a dictionary column: a pandas
  ``Categorical``) and ``residual`` (the closure residual [-], NaN where the loops could not
  be closed). The map's metadata is JSON under the key ``mechscrew`` of the file's
  key-value metadata (:func:`parquet_metadata` reads it). Rows are written chunk by chunk,
  one row group each, so memory is bounded by the row group.

Columns are only ever added, at the end (:data:`ADDED`): a file written before one was added
reads it as NaN. Both are written to a temporary file in the target's folder and replaced atomically.
The metadata is passed around as the NPZ holds it: name → small numpy array. The columns, the
metadata items and the check that a file's agree are :mod:`mechscrew.analysis.map.schema`'s.
"""

from __future__ import annotations

import json
import struct
import zipfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mechscrew.analysis.map.schema import (
    ADDED,
    COLUMNS,
    INT_COLUMNS,
    META_NAMES,
    check,
    map_info,
    meta_arrays,
    meta_json,
)
from mechscrew.exceptions import OutputError
from mechscrew.io import output as _output

__all__ = ["ADDED", "COLUMNS", "FORMATS", "INT_COLUMNS", "MAX_METADATA_BYTES", "MAX_READ_BYTES", "METADATA_KEY",
           "ROW_GROUP", "check", "map_info", "metadata",
           "npz_members", "output_format", "parquet_metadata", "parquet_row_groups", "read", "read_parquet_rows",
           "require", "stored_columns", "with_added", "write"]

#: Accepted suffixes of a map file.
FORMATS = (".npz", ".parquet")
#: Rows per Parquet row group.
ROW_GROUP = 65_536
#: Key of the map's metadata (JSON) in a Parquet file's key-value metadata.
METADATA_KEY = b"mechscrew"
#: Most memory a Parquet map's columns may take read eagerly, and one row group read lazily [bytes]
#: (a 0.8 MB file of repeated rows expands to 20,000,000 rows, 1.6 GB).
MAX_READ_BYTES = 512 << 20
#: Largest JSON metadata of a Parquet map [bytes].
MAX_METADATA_BYTES = 1 << 20
#: Parquet columns that are not driven values (a driven joint may not be named so).
_RESERVED = (*(name for name in COLUMNS if name != "values"), "class")
_PYARROW = "install the parquet extra: pip install 'mechscrew[parquet]' (pyarrow)"


def output_format(path: str | Path) -> str:
    """``"npz"`` or ``"parquet"`` from the suffix of ``path``.

    Raises:
        OutputError: Any other suffix.
    """
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise OutputError(str(path), "is neither an .npz nor a .parquet file",
                          "give an output name ending in .npz or .parquet")
    return suffix[1:]


def _pyarrow(path: str | Path) -> Any:
    """The ``pyarrow`` and ``pyarrow.parquet`` modules, or a one-line refusal naming the extra."""
    try:
        import pyarrow
        import pyarrow.parquet
    except ImportError as err:
        raise OutputError(str(path), "is a Parquet file, which needs pyarrow", _PYARROW) from err
    return pyarrow


def require(path: str | Path, driven: Sequence[str] = ()) -> str:
    """The format of ``path``, checked to be writable here (pyarrow installed for Parquet, and no
    driven joint named like one of its columns), before any work.

    Raises:
        OutputError: A suffix other than .npz or .parquet, Parquet without pyarrow, or a
            driven joint named like a Parquet column.
    """
    kind = output_format(path)
    if kind == "parquet":
        _pyarrow(path)
        _check_names(path, driven)
    return kind


def _check_names(target: str | Path, driven: Sequence[str]) -> None:
    clash = [name for name in driven if name in _RESERVED]
    if clash:
        raise OutputError(str(target), f"the driven joint {clash[0]!r} has the name of a Parquet column",
                          "write the map as .npz")


def write(columns: Mapping[str, np.ndarray], meta: Mapping[str, np.ndarray], folder: Path, target: Path,
          rows: int | None = None) -> None:
    """The columns (memory-mapped (N, …) arrays) and the metadata into ``target``, replaced atomically.

    The file is made in ``folder`` (a temporary folder beside ``target``) and moved into place.

    Args:
        columns: :data:`COLUMNS` → (N, …) arrays (``values`` (N, d) [rad or m], ``q`` (N, nq)).
        meta: The metadata, name → small array (``schema``, ``model``, ``driven``, ``shape``, …).
        folder: A temporary folder on the target's file system.
        target: The .npz or .parquet file.
        rows: Rows per Parquet row group (default :data:`ROW_GROUP`).

    Raises:
        OutputError: The file cannot be written.
    """
    for array in columns.values():
        if isinstance(array, np.memmap):
            array.flush()
    kind = output_format(target)
    partial = folder / f"map.{kind}"
    if kind == "npz":
        _write_npz(columns, meta, folder, partial)
    else:
        _write_parquet(columns, meta, partial, target, ROW_GROUP if rows is None else rows)
    _output.replace(partial, target)  # never through a symbolic link


def _write_npz(columns: Mapping[str, np.ndarray], meta: Mapping[str, np.ndarray], folder: Path, partial: Path) -> None:
    """Stored (uncompressed) members: the columns' .npy files as they are, then the metadata."""
    with zipfile.ZipFile(partial, "w", compression=zipfile.ZIP_STORED, allowZip64=True) as archive:
        for name in COLUMNS:
            source = folder / f"{name}.npy"
            if source.exists():
                archive.write(source, f"{name}.npy")
            else:
                with archive.open(f"{name}.npy", "w", force_zip64=True) as handle:
                    np.lib.format.write_array(handle, np.asarray(columns[name]), allow_pickle=False)
        for name, array in meta.items():
            with archive.open(f"{name}.npy", "w", force_zip64=True) as handle:
                np.lib.format.write_array(handle, np.asarray(array), allow_pickle=False)


def _schema(pa: Any, driven: Sequence[str], nq: int, meta: Mapping[str, Any]) -> Any:
    fields = [pa.field(name, pa.float64(), nullable=False) for name in driven]
    fields += [pa.field("q", pa.list_(pa.float64(), nq), nullable=False), pa.field("closed", pa.bool_(), False)]
    fields += [pa.field(name, pa.int32(), nullable=False) for name in INT_COLUMNS]
    fields += [pa.field("distance", pa.float64()), pa.field("code", pa.int8(), nullable=False),
               pa.field("class", pa.dictionary(pa.int8(), pa.string()), nullable=False),
               pa.field("residual", pa.float64())]
    return pa.schema(fields, metadata={METADATA_KEY: json.dumps(meta).encode()})


def _write_parquet(columns: Mapping[str, np.ndarray], meta: Mapping[str, np.ndarray], partial: Path, target: Path,
                   rows: int) -> None:
    pa = _pyarrow(target)
    pq = pa.parquet
    info = meta_json(meta)
    driven = info["driven"]
    _check_names(target, driven)
    values, q = columns["values"], columns["q"]
    n, nq = q.shape
    classes = pa.array(info["class_names"], pa.string())
    schema = _schema(pa, driven, nq, info)
    with pq.ParquetWriter(partial, schema) as writer:
        for start in range(0, max(n, 1), max(1, rows)):
            part = slice(start, min(n, start + rows))
            arrays = [pa.array(np.ascontiguousarray(values[part, i])) for i in range(len(driven))]
            flat = pa.array(np.ascontiguousarray(q[part]).reshape(-1))
            arrays.append(pa.FixedSizeListArray.from_arrays(flat, nq))
            arrays.append(pa.array(np.asarray(columns["closed"][part], dtype=bool)))
            arrays += [pa.array(np.asarray(columns[name][part], dtype=np.int32)) for name in INT_COLUMNS]
            arrays.append(pa.array(np.asarray(columns["distance"][part], dtype=float), from_pandas=False))
            code = np.asarray(columns["code"][part], dtype=np.int8)
            arrays += [pa.array(code), pa.DictionaryArray.from_arrays(pa.array(code), classes)]
            arrays.append(pa.array(np.asarray(columns["residual"][part], dtype=float), from_pandas=False))
            writer.write_table(pa.Table.from_arrays(arrays, schema=schema), row_group_size=max(1, rows))


def parquet_metadata(path: str | Path) -> dict[str, np.ndarray]:
    """The metadata of a Parquet map, as the NPZ holds it.

    Raises:
        OutputError: pyarrow is missing, or the file is not a mechscrew map.
    """
    pa = _pyarrow(path)
    try:
        schema = pa.parquet.read_schema(Path(path))
    except (OSError, pa.ArrowException) as err:
        raise OutputError(str(path), f"cannot be read ({err})", "give a Parquet file written by mechscrew map") \
            from err
    raw = (schema.metadata or {}).get(METADATA_KEY)
    if raw is not None and len(raw) > MAX_METADATA_BYTES:
        raise OutputError(str(path), f"has {len(raw):,} bytes of map metadata, more than {MAX_METADATA_BYTES:,}",
                          "give a Parquet file written by mechscrew map")
    try:
        return meta_arrays(json.loads(raw)) if raw is not None else {}
    except RecursionError as err:
        raise OutputError(str(path), "has map metadata nested too deeply to be a mechscrew map's",
                          "give a Parquet file written by mechscrew map") from err
    except (ValueError, KeyError, TypeError, AttributeError):
        return {}


def stored_columns(path: str | Path) -> tuple[str, ...]:
    """The :data:`COLUMNS` a map file holds (``values`` always: its columns are the driven joints'):
    a file written before a column of :data:`ADDED` was added lacks it.

    Raises:
        OutputError: The file cannot be read (or is Parquet without pyarrow).
    """
    if output_format(path) == "npz":
        members = npz_members(path)
        return tuple(name for name in COLUMNS if name in members)
    pa = _pyarrow(path)
    try:
        names = set(pa.parquet.read_schema(Path(path)).names)
    except (OSError, pa.ArrowException) as err:
        raise OutputError(str(path), f"cannot be read ({err})", "give a Parquet file written by mechscrew map") \
            from err
    return tuple(name for name in COLUMNS if name == "values" or name in names)


def with_added(columns: Mapping[str, Any]) -> dict[str, Any]:
    """The columns with those of :data:`ADDED` that a file lacks, as NaN (as many rows as ``code``)."""
    out = dict(columns)
    for name in ADDED:
        if name not in out:
            out[name] = np.full(columns["code"].shape[0], np.nan)
    return out


def _row_bytes(path: str | Path, schema: Any, names: Sequence[str]) -> int:
    """Memory one row of the columns ``names`` takes once read [bytes], from the file's schema.

    Raises:
        OutputError: A column is missing or not of fixed width (no mechscrew map's is).
    """
    pa = _pyarrow(path)
    total = 0
    for name in names:
        index = schema.get_field_index(name)
        kind = schema.field(index).type if index >= 0 else None
        width = 1
        while kind is not None and pa.types.is_fixed_size_list(kind):
            width *= kind.list_size
            kind = kind.value_type
        if kind is None or not (pa.types.is_primitive(kind) and kind.bit_width > 0):
            raise OutputError(str(path), f"is a damaged map (column {name} missing or not of fixed width)",
                              "give a file written by mechscrew map")
        total += width * max(1, kind.bit_width // 8)
    return total


def _read_columns(path: str | Path, schema: Any, driven: Sequence[str]) -> list[str]:
    names = set(schema.names)
    return [*driven, *(name for name in COLUMNS if name != "values" and name in names)]


def parquet_row_groups(path: str | Path, driven: Sequence[str] = ()) -> list[int]:
    """The number of rows of each row group of a Parquet map, each within :data:`MAX_READ_BYTES` once read.

    Raises:
        OutputError: A row group would take more than :data:`MAX_READ_BYTES` in memory.
    """
    pa = _pyarrow(path)
    handle = pa.parquet.ParquetFile(Path(path))
    metadata = handle.metadata
    groups = [metadata.row_group(i).num_rows for i in range(metadata.num_row_groups)]
    row = _row_bytes(path, handle.schema_arrow, _read_columns(path, handle.schema_arrow, driven))
    if groups and max(groups) * row > MAX_READ_BYTES:
        raise OutputError(str(path), f"has a row group of {max(groups):,} rows ({max(groups) * row:,} bytes once "
                          f"read), more than {MAX_READ_BYTES:,}", "write the map with mechscrew map (row groups "
                          f"of {ROW_GROUP:,} rows)")
    return groups


def _bound_eager(path: str | Path, driven: Sequence[str]) -> None:
    """Refuse a Parquet map whose columns would take more than :data:`MAX_READ_BYTES` read eagerly."""
    pa = _pyarrow(path)
    handle = pa.parquet.ParquetFile(Path(path))
    rows = handle.metadata.num_rows
    size = rows * _row_bytes(path, handle.schema_arrow, _read_columns(path, handle.schema_arrow, driven))
    if size > MAX_READ_BYTES:
        raise OutputError(str(path), f"has {rows:,} rows, {size:,} bytes once read, more than {MAX_READ_BYTES:,} "
                          "read at once", "read it lazily: read_map(path, lazy=True)")


def read_parquet_rows(path: str | Path, group: int | None, name: str, driven: Sequence[str]) -> np.ndarray:
    """One column of a Parquet map as the NPZ holds it (``values`` (n, d), ``q`` (n, nq), …).

    Args:
        path: The file.
        group: A row group, or None for the whole file.
        name: One of :data:`COLUMNS`.
        driven: The driven joints (the columns of ``values``).
    """
    pa = _pyarrow(path)
    handle = pa.parquet.ParquetFile(Path(path))
    wanted = list(driven) if name == "values" else [name]
    table = handle.read(columns=wanted) if group is None else handle.read_row_group(group, columns=wanted)
    if name == "values":
        if not driven:
            return np.zeros((table.num_rows, 0))
        return np.stack([table[j].to_numpy() for j in driven], axis=1)
    column = table[name].combine_chunks()
    if name == "q":
        width = column.type.list_size
        return np.asarray(column.flatten().to_numpy(zero_copy_only=False), dtype=float).reshape(-1, width)
    return np.asarray(column.to_numpy(zero_copy_only=False))


def npz_members(path: str | Path) -> dict[str, np.ndarray]:
    """Every member of a stored (uncompressed) NPZ, memory-mapped read-only at its offset in the zip.

    Raises:
        OutputError: The file is not a zip of stored .npy members.
    """
    out: dict[str, np.ndarray] = {}
    try:
        with zipfile.ZipFile(Path(path)) as archive, open(path, "rb") as handle:
            for info in archive.infolist():
                if info.compress_type != zipfile.ZIP_STORED or not info.filename.endswith(".npy"):
                    raise OutputError(str(path), f"member {info.filename} is compressed or not .npy",
                                      "give an NPZ written by mechscrew map")
                handle.seek(info.header_offset)
                local = handle.read(30)
                if local[:4] != b"PK\x03\x04":
                    raise OutputError(str(path), "is a damaged zip", "give an NPZ written by mechscrew map")
                name_length, extra_length = struct.unpack("<HH", local[26:30])
                handle.seek(info.header_offset + 30 + name_length + extra_length)
                version = np.lib.format.read_magic(handle)
                reader = np.lib.format.read_array_header_1_0 if version == (1, 0) else \
                    np.lib.format.read_array_header_2_0
                shape, fortran, dtype = reader(handle)
                if dtype.hasobject:
                    raise OutputError(str(path), f"member {info.filename} holds objects",
                                      "give an NPZ written by mechscrew map")
                name = info.filename[:-4]
                if int(np.prod(shape, dtype=object)) * dtype.itemsize > info.file_size:
                    raise OutputError(str(path), f"member {info.filename} is shorter than its header says",
                                      "give an NPZ written by mechscrew map")
                if int(np.prod(shape)) == 0 or dtype.itemsize == 0:
                    out[name] = np.zeros(shape, dtype=dtype)
                    continue
                out[name] = np.memmap(Path(path), dtype=dtype, mode="r", offset=handle.tell(), shape=shape,
                                      order="F" if fortran else "C")
    except (OSError, ValueError, zipfile.BadZipFile, struct.error) as err:
        raise OutputError(str(path), f"cannot be read ({err})", "give an NPZ written by mechscrew map") from err
    return out


def read(path: str | Path, schema: str) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """The metadata and the columns (:data:`COLUMNS`) of a map file, by its suffix, checked
    (:func:`check`): an NPZ's columns memory-mapped from the file (the memory does not grow with
    the map), a Parquet file's read into memory.

    Raises:
        OutputError: Another suffix, not a mechscrew map of ``schema``, or a damaged one.
    """
    kind = output_format(path)
    meta = metadata(path, schema)
    try:
        if kind == "parquet":
            driven = [str(x) for x in meta["driven"]]
            pa = _pyarrow(path)
            try:
                _bound_eager(path, driven)
                stored = stored_columns(path)
                columns = {name: read_parquet_rows(path, None, name, driven) for name in COLUMNS if name in stored}
            except (OSError, pa.ArrowException) as err:
                raise OutputError(str(path), f"cannot be read ({err})", "give a file written by mechscrew map") \
                    from err
        else:
            members = npz_members(path)
            missing = [name for name in COLUMNS if name not in members and name not in ADDED]
            if missing:
                raise OutputError(str(path), f"has no column {missing[0]}", "give an NPZ written by mechscrew map")
            columns = {name: members[name] for name in COLUMNS if name in members}
        columns = with_added(columns)
        check(path, meta, columns)
    except (KeyError, ValueError, TypeError, AttributeError, IndexError, MemoryError, RecursionError) as err:
        raise OutputError(str(path), "cannot be read (" + " ".join(str(err).split()) + ")",
                          "give a file written by mechscrew map") from err
    return meta, columns


def _npz_metadata(path: str | Path) -> dict[str, np.ndarray]:
    """The known metadata items of an NPZ (:data:`META_NAMES`; no other member is read)."""
    members = npz_members(path)
    return {name: np.array(members[name]) for name in META_NAMES if name in members}


def metadata(path: str | Path, schema: str) -> dict[str, np.ndarray]:
    """The metadata of a map file of either format.

    Raises:
        OutputError: Another suffix, or not a mechscrew map of ``schema``.
    """
    meta = parquet_metadata(path) if output_format(path) == "parquet" else _npz_metadata(path)
    if "schema" not in meta or str(meta["schema"]) != schema:
        raise OutputError(str(path), "is not a mechscrew map", f"give a file written by mechscrew map ({schema})")
    return meta
