"""Hostile description files for the security tests, and a measured CLI run."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from .conftest import MODELS, ROOT

XACRO_NS = 'xmlns:xacro="http://www.ros.org/wiki/xacro"'
FOUR_BAR = (MODELS / "four_bar.urdf").read_text()

#: A small MJCF model (one hinge), into which includes are spliced.
MJCF = """<mujoco model="pendulum">
  <worldbody>
    <body name="arm">
      <joint name="hinge" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 1 0 0" size="0.05"/>
    </body>
  </worldbody>
  {include}
</mujoco>
"""


def xacro_robot(body: str) -> str:
    """A xacro document around ``body``."""
    return f'<?xml version="1.0"?>\n<robot name="r" {XACRO_NS}>\n{body}\n</robot>\n'


def macro_bomb(levels: int = 30) -> str:
    """2^levels macro expansions: each macro calls the one below twice."""
    lines = ['<xacro:macro name="m0"><link name="l"/></xacro:macro>']
    lines += [f'<xacro:macro name="m{i}"><xacro:m{i - 1}/><xacro:m{i - 1}/></xacro:macro>'
              for i in range(1, levels + 1)]
    lines.append(f"<xacro:m{levels}/>")
    return xacro_robot("\n".join(lines))


def doubled_property(levels: int = 40) -> str:
    """A property doubled ``levels`` times (2^40 characters)."""
    lines = ['<xacro:property name="p0" value="aaaaaaaaaa"/>']
    lines += [f'<xacro:property name="p{i}" value="${{p{i - 1}}}${{p{i - 1}}}"/>' for i in range(1, levels + 1)]
    lines.append(f'<link name="${{p{levels}}}"/>')
    return xacro_robot("\n".join(lines))


def yaml_anchor_bomb() -> str:
    """Nine levels of nine aliases: 9^9 strings once expanded."""
    lines = ['a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    previous = "a"
    for name in "bcdefghi":
        lines.append(f"{name}: &{name} [" + ", ".join([f"*{previous}"] * 9) + "]")
        previous = name
    return "\n".join(lines) + "\n"


def utf16_entity(document: str) -> bytes:
    """``document`` with an internal entity, encoded as UTF-16 (the raw bytes hide ``<!DOCTYPE``)."""
    root = document.split("<", 2)[1].split()[0].rstrip(">")
    text = (f'<?xml version="1.0" encoding="UTF-16"?>\n<!DOCTYPE {root} [<!ENTITY secret "expanded">]>\n'
            + document.replace('name="ground"', 'name="&secret;"', 1))
    return text.encode("utf-16")


def with_loop_name(name_attribute: str) -> str:
    """The four-bar with its loop ``B`` renamed (``name_attribute`` is the quoted attribute value)."""
    return FOUR_BAR.replace('<loop name="B"', f"<loop name={name_attribute}")


@dataclass(frozen=True)
class Run:
    """One command-line run in a fresh interpreter."""

    code: int
    stdout: str
    stderr: str
    seconds: float
    peak_bytes: int  # the largest resident set of the CLI process and of its children (the sandbox)
    cpu_seconds: float  # CPU time of the CLI process and of its children


_MEASURE = """
import json, resource, sys
from mechscrew.cli.main import main
code = main(sys.argv[1:])
own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
peak = max(own.ru_maxrss, children.ru_maxrss)
cpu = own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime
sys.stdout.flush()
sys.stderr.write("\\n@@" + json.dumps({"code": code, "peak_kib": peak, "cpu": cpu}))
"""


def run_cli(*args: str, timeout: float = 60.0, env: dict[str, str] | None = None) -> Run:
    """Run ``mechscrew ARGS`` in a fresh interpreter; measure wall time and peak memory."""
    start = time.perf_counter()
    result = subprocess.run(
        [sys.executable, "-c", _MEASURE, *args], capture_output=True, text=True, timeout=timeout, check=False,
        cwd=str(ROOT), env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin", **(env or {})},
    )
    seconds = time.perf_counter() - start
    stderr, _, tail = result.stderr.rpartition("\n@@")
    if not tail:
        return Run(result.returncode, result.stdout, result.stderr, seconds, 0, 0.0)
    info = json.loads(tail)
    return Run(int(info["code"]), result.stdout, stderr, seconds, int(info["peak_kib"]) * 1024, float(info["cpu"]))


def one_error_line(text: str) -> str:
    """The single ``mechscrew: error:`` line of ``text`` (asserts there is exactly one line)."""
    lines = [line for line in text.splitlines() if line.strip()]
    assert len(lines) == 1, text
    assert lines[0].startswith("mechscrew: error: "), text
    assert "Traceback" not in text
    return lines[0]


def write(path: Path, text: str | bytes) -> Path:
    """Write a file (text or bytes) and return its path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path
