"""Compressed mesh containers, unpacked within a bound before any mesh reader sees them.

trimesh unpacks ``.zip``, ``.3mf``, ``.zae``, ``.3dxml`` (ZIP archives) and ``.bz2``,
``.gz`` files itself, in memory and without a limit: a 1.5 MB archive can expand to
gigabytes. :func:`unpack` does it first, streaming each member and stopping at a bound on
the bytes produced, so trimesh only ever gets plain data:

- a ZIP-based file is re-packed with its members *stored* (uncompressed), each read at
  most to the bound, all of them together too; an archive inside the archive is refused;
- a ``.bz2``/``.gz`` file is decompressed to the bound, and read as the format its name
  gives without the suffix (``arm.stl.bz2`` is an STL);
- any other file is returned as it is, unless its bytes are a ZIP archive (pycollada opens a
  ``.dae`` that is one as an archive): that is re-packed as above.

Standard library only.
"""

from __future__ import annotations

import bz2
import io
import zipfile
import zlib
from dataclasses import dataclass

__all__ = ["ARCHIVES", "STREAMS", "Unpacked", "UnpackRefused", "unpack"]

#: File types that are ZIP archives (trimesh opens them with zipfile).
ARCHIVES = ("zip", "3mf", "zae", "3dxml")
#: File types that are one compressed stream.
STREAMS = ("bz2", "gz")
#: Most members of an archive.
_MAX_MEMBERS = 256
#: Bytes decompressed at a time [bytes].
_CHUNK = 1 << 20


class UnpackRefused(Exception):  # noqa: N818 - a refusal
    """A container that expands beyond the bound, nests containers or is corrupt.

    Attributes:
        reason: Why, in words fit for a remark.
    """

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


@dataclass(frozen=True)
class Unpacked:
    """Data a mesh reader may read without further decompression.

    Attributes:
        data: The bytes (a stored ZIP archive for the ZIP-based types).
        file_type: The type to read them as (``"stl"`` for ``arm.stl.bz2``).
    """

    data: bytes
    file_type: str


def _file_type(name: str) -> str:
    lowered = name.lower()
    return lowered.rsplit(".", 1)[-1] if "." in lowered else ""


def _stream(data: bytes, kind: str, limit: int) -> bytes:
    """Decompress one bz2 or gzip stream, refusing more than ``limit`` bytes out."""
    decompressor = bz2.BZ2Decompressor() if kind == "bz2" else zlib.decompressobj(wbits=47)  # 47: gzip or zlib
    out = io.BytesIO()
    pending = data
    try:
        while True:
            chunk = decompressor.decompress(pending, max_length=_CHUNK)
            pending = b""
            out.write(chunk)
            if out.tell() > limit:
                raise UnpackRefused(f"expands to more than {limit:,} bytes when decompressed")
            if kind == "bz2":
                done = decompressor.eof or (decompressor.needs_input and not chunk)  # type: ignore[union-attr]
            else:
                done = decompressor.eof or (not decompressor.unconsumed_tail and not chunk)  # type: ignore[union-attr]
                pending = decompressor.unconsumed_tail  # type: ignore[union-attr]
            if done:
                return out.getvalue()
    except (OSError, EOFError, ValueError, zlib.error) as err:
        raise UnpackRefused(f"is not a valid {kind} file ({err})") from err


def _archive(data: bytes, limit: int) -> bytes:
    """Re-pack a ZIP archive with its members stored, refusing more than ``limit`` bytes out."""
    out = io.BytesIO()
    total = 0
    try:
        with zipfile.ZipFile(io.BytesIO(data)) as source, zipfile.ZipFile(out, "w", zipfile.ZIP_STORED) as stored:
            members = source.infolist()
            if len(members) > _MAX_MEMBERS:
                raise UnpackRefused(f"holds more than {_MAX_MEMBERS} files")
            for member in members:
                if member.is_dir():
                    continue
                if _file_type(member.filename) in ARCHIVES + STREAMS + ("tar",):
                    raise UnpackRefused(f"holds another archive ({member.filename})")
                with source.open(member) as handle:
                    content = handle.read(limit - total + 1)
                total += len(content)
                if total > limit:
                    raise UnpackRefused(f"expands to more than {limit:,} bytes when decompressed")
                stored.writestr(member.filename, content)
    except (zipfile.BadZipFile, zipfile.LargeZipFile, NotImplementedError, OSError, EOFError, ValueError,
            zlib.error, RuntimeError) as err:
        raise UnpackRefused(f"is not a readable ZIP archive ({type(err).__name__})") from err
    return out.getvalue()


def unpack(data: bytes, name: str, limit: int) -> Unpacked:
    """Decompress a mesh file's containers, producing at most ``limit`` bytes.

    Args:
        data: The file's bytes.
        name: The file's name (its suffixes decide the type).
        limit: Most bytes decompressed, all members together [bytes].

    Raises:
        UnpackRefused: The data expands beyond ``limit``, holds a nested archive or is corrupt.
    """
    kind = _file_type(name)
    if kind in ARCHIVES or data[:4] in (b"PK\x03\x04", b"PK\x05\x06"):
        return Unpacked(_archive(data, limit), kind)
    if kind in STREAMS:
        inner = name[: -len(kind) - 1]
        inner_kind = _file_type(inner)
        if inner_kind in ARCHIVES + STREAMS + ("tar",):
            raise UnpackRefused(f"is a compressed {inner_kind} archive; unpack it and refer to the mesh itself")
        return Unpacked(_stream(data, kind, limit), inner_kind)
    return Unpacked(data, kind)
