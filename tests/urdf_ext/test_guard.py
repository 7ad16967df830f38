"""urdf_ext._guard: confined reads (links followed, regular files only, bounded) and DTD refusal."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from lxml import etree

from urdf_ext._guard import (
    DtdRefused,
    FileRefused,
    MissingFile,
    confined,
    inside,
    read_confined,
    refuse_dtd,
    safe_parser,
)


def _tree(tmp_path: Path) -> tuple[Path, Path]:
    allowed, outside = tmp_path / "allowed", tmp_path / "outside"
    allowed.mkdir()
    outside.mkdir()
    (allowed / "a.txt").write_bytes(b"inside")
    (outside / "s.txt").write_bytes(b"secret")
    return allowed, outside


def test_inside_and_confined_follow_links_and_decide_on_the_path(tmp_path: Path) -> None:
    allowed, outside = _tree(tmp_path)
    (allowed / "link").symlink_to(outside / "s.txt")
    assert confined(allowed / "a.txt", [allowed]) == (allowed / "a.txt").resolve()
    assert confined(allowed / "link", [allowed]) is None  # it resolves outside
    assert confined(allowed / "sub" / ".." / ".." / "outside" / "s.txt", [allowed]) is None
    assert confined(allowed / "not_yet_there", [allowed]) == (allowed / "not_yet_there").resolve()
    assert inside(allowed.resolve(), [allowed]) and not inside(tmp_path.resolve(), [allowed])
    assert not inside(Path(str(allowed.resolve()) + "_twin"), [allowed])  # a prefix is no parent


def test_read_confined_reads_inside_and_refuses_outside_alike_whether_it_exists(tmp_path: Path) -> None:
    allowed, outside = _tree(tmp_path)
    assert read_confined(allowed / "a.txt", [allowed], 100) == b"inside"
    answers = []
    for name in (outside / "s.txt", outside / "missing.txt"):
        with pytest.raises(FileRefused) as err:
            read_confined(name, [allowed], 100, "included file")
        assert not isinstance(err.value, MissingFile)
        assert err.value.reason == f"included file resolves outside the allowed folders ({allowed})"
        assert err.value.fix.endswith("allow a folder as a package path") and err.value.hint == "package_path.allow"
        answers.append(err.value.reason)
    assert answers[0] == answers[1]


def test_missing_files_and_non_regular_files(tmp_path: Path) -> None:
    allowed, _ = _tree(tmp_path)
    with pytest.raises(MissingFile, match="file cannot be read"):
        read_confined(allowed / "gone.txt", [allowed], 100)
    with pytest.raises(FileRefused, match="is not a regular file") as err:
        read_confined(allowed, [allowed], 100)
    assert err.value.fix == "include regular files only"
    fifo = allowed / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(FileRefused, match="YAML file is not a regular file"):  # and it does not block
        read_confined(fifo, [allowed], 100, "YAML file")


def test_the_size_bound(tmp_path: Path) -> None:
    allowed, _ = _tree(tmp_path)
    assert read_confined(allowed / "a.txt", [allowed], 6) == b"inside"
    with pytest.raises(FileRefused, match="file has 6 bytes, more than the limit of 5"):
        read_confined(allowed / "a.txt", [allowed], 5)


@pytest.mark.parametrize(("document", "what"), [
    (b'<!DOCTYPE r [<!ENTITY e "x">]><r a="&e;"/>', "<!DOCTYPE>"),
    (b'<!DOCTYPE r SYSTEM "http://example.com/r.dtd"><r/>', "<!DOCTYPE>"),
    (b"<!DOCTYPE r><r/>", "<!DOCTYPE>"),
    ('<?xml version="1.0" encoding="UTF-16"?><!DOCTYPE r [<!ENTITY e "x">]><r/>'.encode("utf-16"), "<!DOCTYPE>"),
])
def test_documents_declaring_a_dtd_are_refused(document: bytes, what: str) -> None:
    root = etree.fromstring(document, safe_parser())
    with pytest.raises(DtdRefused) as err:
        refuse_dtd(root)
    assert err.value.what == what


def test_a_plain_document_passes_and_the_parser_resolves_nothing() -> None:
    refuse_dtd(etree.fromstring(b"<r><a>x</a></r>", safe_parser()))
    root = etree.fromstring(b'<!DOCTYPE r [<!ENTITY e SYSTEM "file:///etc/hostname">]><r>&e;</r>', safe_parser())
    assert root.text is None and root[0].tag is etree.Entity  # left unexpanded: the file is never read
    with pytest.raises(DtdRefused):
        refuse_dtd(root)
