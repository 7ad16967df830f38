"""urdf_ext._unpack: mesh containers decompressed within a bound, nested archives refused."""

from __future__ import annotations

import bz2
import gzip
import io
import zipfile

import pytest

from urdf_ext._unpack import Unpacked, UnpackRefused, unpack

STL = b"solid s\nendsolid s\n"


def _zip(members: dict[str, bytes], method: int = zipfile.ZIP_DEFLATED) -> bytes:
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", method) as archive:
        for name, data in members.items():
            archive.writestr(name, data)
    return out.getvalue()


def _members(data: bytes) -> dict[str, tuple[int, bytes]]:
    with zipfile.ZipFile(io.BytesIO(data)) as archive:
        return {i.filename: (i.compress_type, archive.read(i)) for i in archive.infolist()}


def test_plain_files_pass_unchanged() -> None:
    assert unpack(STL, "arm.STL", 10) == Unpacked(STL, "stl")  # the bound is for decompressed bytes only
    assert unpack(STL, "mesh", 100).file_type == ""


@pytest.mark.parametrize(("compress", "suffix"), [(bz2.compress, "bz2"), (gzip.compress, "gz")])
def test_a_compressed_stream_is_read_as_the_type_under_its_suffix(compress, suffix: str) -> None:  # type: ignore[no-untyped-def]
    assert unpack(compress(STL), f"arm.stl.{suffix}", 1000) == Unpacked(STL, "stl")
    with pytest.raises(UnpackRefused, match="expands to more than 100,000 bytes when decompressed"):
        unpack(compress(b"\0" * 10_000_000), f"bomb.stl.{suffix}", 100_000)
    with pytest.raises(UnpackRefused, match=f"is not a valid {suffix} file"):
        unpack(b"not compressed at all", f"arm.stl.{suffix}", 1000)
    with pytest.raises(UnpackRefused, match="is a compressed tar archive"):
        unpack(compress(STL), f"arm.tar.{suffix}", 1000)


def test_an_archive_is_repacked_with_its_members_stored() -> None:
    data = _zip({"model/mesh.stl": STL, "model/tex.png": b"\x89PNG"})
    out = unpack(data, "arm.zae", 1000)
    assert out.file_type == "zae"
    assert _members(out.data) == {"model/mesh.stl": (zipfile.ZIP_STORED, STL),
                                  "model/tex.png": (zipfile.ZIP_STORED, b"\x89PNG")}
    # a .dae whose bytes are a ZIP archive is one (pycollada would open it as such)
    assert _members(unpack(data, "arm.dae", 1000).data)["model/mesh.stl"][0] == zipfile.ZIP_STORED


def test_archives_are_bounded_and_never_nested() -> None:
    with pytest.raises(UnpackRefused, match="expands to more than 1,000 bytes"):
        unpack(_zip({"a.stl": b"\0" * 600, "b.stl": b"\0" * 600}), "arm.zip", 1000)
    unpack(_zip({"a.stl": b"\0" * 500, "b.stl": b"\0" * 500}), "arm.zip", 1000)  # exactly the bound
    with pytest.raises(UnpackRefused, match=r"holds another archive \(inner.zip\)"):
        unpack(_zip({"inner.zip": _zip({"a.stl": STL})}), "arm.3mf", 10_000)
    with pytest.raises(UnpackRefused, match="holds more than 256 files"):
        unpack(_zip({f"{i}.stl": b"" for i in range(257)}), "arm.zip", 10_000)
    with pytest.raises(UnpackRefused, match=r"is not a readable ZIP archive \(BadZipFile\)"):
        unpack(b"PK\x03\x04 broken", "arm.zip", 10_000)
