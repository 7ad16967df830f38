"""The one progress bar (mechscrew.io.progress): tqdm on a terminal, nothing anywhere else."""

from __future__ import annotations

import io
import subprocess
import sys

from mechscrew.io.progress import progress_bar


class _Terminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def test_on_a_terminal_the_bar_shows_the_count_a_rate_and_an_eta() -> None:
    stream = _Terminal()
    with progress_bar(40, True, "analysing", "pose", stream=stream) as advance:
        for done in range(1, 41):
            advance(done)
    text = stream.getvalue()
    assert "analysing" in text and "0/40" in text  # the first frame, drawn at once
    assert "pose/s" in text and "<" in text  # a rate, and the elapsed<remaining time


def test_not_asked_or_not_a_terminal_nothing_is_drawn() -> None:
    for stream, shown in ((_Terminal(), False), (io.StringIO(), True)):
        with progress_bar(40, shown, "analysing", stream=stream) as advance:
            advance(20)
            advance(40)
        assert stream.getvalue() == ""


def test_nothing_to_count_draws_nothing() -> None:
    stream = _Terminal()
    with progress_bar(0, True, "closing", stream=stream) as advance:
        advance(0)
    assert stream.getvalue() == ""


def test_to_a_pipe_nothing_is_written_and_tqdm_is_not_imported() -> None:
    """In a process of its own, stderr a pipe: the bar asked for draws nothing, and tqdm stays unloaded."""
    code = ("import sys\nfrom mechscrew.io.progress import progress_bar\n"
            "with progress_bar(100, True, 'mapping') as advance:\n    advance(50)\n    advance(100)\n"
            "print('tqdm' in sys.modules)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and done.stdout == "False\n" and done.stderr == ""
