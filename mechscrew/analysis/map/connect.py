"""Connecting to a Dask scheduler: its TLS files, the deadline, and a failure told in one line.

A scheduler is trusted by design: Dask sends pickled functions and results both ways, so
a scheduler (or anything answering at its address) can run code in this process. Connect
only to a scheduler you run; over a network, use ``tls://`` with :class:`TlsFiles` (Dask's
:class:`distributed.security.Security`), which checks the scheduler's certificate against
your certificate authority and presents this client's own.

distributed's ``Client(timeout=...)`` bounds the TCP connection but not the handshake
that follows, so a silent server keeps it waiting far longer: :func:`wait` bounds the
whole attempt from the caller's side, and :func:`quiet_client` makes the half-made client
that a failed attempt leaves behind close silently.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from dataclasses import dataclass
from typing import Any

from mechscrew.exceptions import ConfigurationError

__all__ = ["Failure", "TlsFiles", "collect_quietly", "quiet_client", "security", "wait"]

#: Seconds allowed to import distributed before the deadline starts.
IMPORT_ALLOWANCE = 60.0


@dataclass(frozen=True)
class TlsFiles:
    """The PEM files of a TLS connection to a scheduler (``tls://HOST:PORT``).

    Attributes:
        ca_file: The certificate authority that signed the scheduler's certificate.
        cert_file: This client's certificate, or ``None`` when the scheduler asks for none.
        key_file: Its private key, or ``None`` when it is in ``cert_file``.
    """

    ca_file: str
    cert_file: str | None = None
    key_file: str | None = None

    def check(self, source: str, scheduler: str | None) -> None:
        """Refuse files that are not there, a key without a certificate, or a scheme other than ``tls://``.

        Raises:
            ConfigurationError: One line naming the option and the fix.
        """
        if scheduler is None or not scheduler.startswith("tls://"):
            raise ConfigurationError(source, scheduler or "", "TLS files are given for a scheduler that is not "
                                     "tls://", "give the scheduler as tls://HOST:PORT, or drop the TLS files",
                                     option="scheduler", hint="scheduler.tls")
        if self.key_file is not None and self.cert_file is None:
            raise ConfigurationError(source, self.key_file, "is a key without a certificate",
                                     "give its certificate too", option="tls.key_file", hint="tls.cert")
        for option, path in (("tls.ca_file", self.ca_file), ("tls.cert_file", self.cert_file),
                             ("tls.key_file", self.key_file)):
            if path is not None and not os.path.isfile(path):
                raise ConfigurationError(source, path, "is not a file", "give the PEM file", option=option)


@dataclass(frozen=True)
class Failure:
    """Why the connection failed: a malformed address (``address``), an answer that is no
    Dask scheduler's (``answered``), or neither, in words."""

    address: bool
    text: str
    answered: bool = False


def collect_quietly() -> None:
    """Collect what a failed connection left (a half-made Client), its finaliser's complaints unprinted."""
    import gc

    hook = sys.unraisablehook
    sys.unraisablehook = lambda unraisable: None
    try:
        gc.collect()
    finally:
        sys.unraisablehook = hook


def security(tls: TlsFiles | None, scheduler: str | None) -> Any:
    """The ``security=`` argument of ``distributed.Client``: Dask's Security for ``tls``, else ``None``.

    A ``tls://`` scheduler without files is left to Dask's configuration
    (``distributed.comm.tls.*``), as ``dask`` itself does.
    """
    if tls is None:
        return None
    from distributed.security import Security

    return Security(tls_ca_file=tls.ca_file, tls_client_cert=tls.cert_file, tls_client_key=tls.key_file,
                    require_encryption=True)


def wait(thread: threading.Thread, imported: threading.Event, timeout: float) -> bool:
    """Wait for a connecting ``thread``: until distributed is imported, then ``timeout`` seconds more.

    Returns:
        Whether the thread is done (connected or failed); ``False`` when the deadline passed.
    """
    imported.wait(IMPORT_ALLOWANCE)
    deadline = time.monotonic() + timeout + 0.5
    thread.join(max(0.0, deadline - time.monotonic()))
    return not thread.is_alive()


def quiet_client(distributed: Any) -> Any:
    """distributed's ``Client`` class, made to close silently when it never connected.

    A client whose connection failed is garbage-collected later (at the latest at exit),
    and distributed's finaliser then tries to close it, waits, and prints its own
    ``TimeoutError`` traceback. A client that never ran has nothing to close.
    """

    class QuietClient(distributed.Client):  # type: ignore[misc, name-defined]
        def __del__(self) -> None:
            if getattr(self, "status", None) != "running":
                return
            try:
                super().__del__()
            except Exception:  # noqa: BLE001  closing is best effort, at exit
                return

    return QuietClient
