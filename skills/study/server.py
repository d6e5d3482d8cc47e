"""Serving a study: uvicorn, with timeouts on every socket.

uvicorn waits for a request's head with no deadline of its own (a client sending its headers a
byte a second would hold the connection for ever). :class:`TimedH11Protocol` gives every
request head ``header_timeout_seconds`` from its first byte (and a new connection as long to
send one), then answers 408 and closes; idle connections are closed after
``keep_alive_seconds`` (uvicorn's own keep-alive timeout) and bodies get
``body_timeout_seconds`` (:func:`adverbs.skills.study.app.read_json`). A request head is at most
16 KiB (h11's bound; beyond, 400) and at most :data:`CONNECTIONS` connections are served at once
(beyond, 503).

:func:`serve` binds the socket itself (so ``--port 0`` names the port it got, and a port taken is
said in a sentence), prints the addresses, and serves until Ctrl-C.
"""

from __future__ import annotations

import asyncio
import logging
import socket
from collections.abc import Callable
from urllib.parse import urlsplit

import h11
import uvicorn
from uvicorn.protocols.http.h11_impl import H11Protocol

from adverbs.skills.study.config import StudyError
from adverbs.skills.study.guard import HEAD_BYTES

__all__ = ["TimedH11Protocol", "serve", "allowed", "listen", "CONNECTIONS", "HEAD_BYTES"]

CONNECTIONS = 2000
"""Connections the server keeps open at most."""
BACKLOG = 2048
_LATE = b'{"error": "the request did not arrive in time"}'
TIMED_OUT = (
    b"HTTP/1.1 408 Request Timeout\r\ncontent-type: application/json; charset=utf-8\r\n"
    b"connection: close\r\ncontent-length: " + str(len(_LATE)).encode() + b"\r\n\r\n" + _LATE
)


class TimedH11Protocol(H11Protocol):
    """uvicorn's h11 protocol with a deadline on every request head (see the module
    docstring); ``head_timeout`` is set on the class by :func:`serve`."""

    head_timeout = 10.0

    def connection_made(self, transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._head_timer: asyncio.TimerHandle | None = None
        self._arm()

    def _arm(self) -> None:
        if self._head_timer is None:
            self._head_timer = self.loop.call_later(self.head_timeout, self._head_late)

    def _disarm(self) -> None:
        if self._head_timer is not None:
            self._head_timer.cancel()
            self._head_timer = None

    def data_received(self, data: bytes) -> None:
        if self.conn.their_state is h11.IDLE:
            self._arm()
        super().data_received(data)
        if self.conn.their_state is not h11.IDLE:
            self._disarm()

    def connection_lost(self, exc: Exception | None) -> None:
        self._disarm()
        super().connection_lost(exc)

    def _head_late(self) -> None:
        self._head_timer = None
        if self.transport.is_closing() or self.conn.their_state is not h11.IDLE:
            return
        self.transport.write(TIMED_OUT)
        self.transport.close()


def allowed(base_url: str | None, host: str, port: int) -> tuple[set[str], set[str]]:
    """The ``Host`` values and origins the study answers: its public address's, and the
    address it listens on (when that is one address, not every one)."""
    hosts, origins = set(), set()
    local = (
        {"127.0.0.1", "localhost", "[::1]"} if host in ("127.0.0.1", "localhost", "::1") else set()
    )
    if host not in ("0.0.0.0", "::", "") and host not in local:
        local.add(f"[{host}]" if ":" in host else host)
    for name in local:
        hosts.add(f"{name}:{port}")
        origins.add(f"http://{name}:{port}")
    if base_url:
        parts = urlsplit(base_url)
        netloc = parts.netloc.lower()
        hosts.add(netloc)
        default = {"https": 443, "http": 80}[parts.scheme]
        if parts.port is None:
            hosts.add(f"{netloc}:{default}")
        elif parts.port == default:
            hosts.add(netloc.rsplit(":", 1)[0])
        origins.add(f"{parts.scheme}://{netloc}")
    return hosts, origins


def listen(host: str, port: int) -> socket.socket:
    """A listening socket on ``host:port`` (0: a free port).

    Raises
    ------
    StudyError
        The address cannot be listened on (the port is taken, the address is not this
        machine's).
    """
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)
        family, kind, proto, _, address = infos[0]
        sock = socket.socket(family, kind, proto)
    except OSError as error:
        raise StudyError(f"cannot listen on {host}: {error.strerror or error}") from None
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind(address)
        sock.listen(BACKLOG)
    except OSError as error:
        sock.close()
        raise StudyError(
            f"cannot listen on {host}:{port} ({error.strerror or error}); pass another --port, "
            f"or --port 0 for a free one"
        ) from None
    sock.set_inheritable(True)
    return sock


def _logging(say: Callable[[str], None]) -> dict:
    """uvicorn's log: warnings and errors as one line each, no access log."""
    return {
        "version": 1,
        "disable_existing_loggers": False,
        "formatters": {"line": {"format": "note: %(message)s"}},
        "handlers": {
            "line": {
                "class": "logging.StreamHandler",
                "formatter": "line",
                "stream": "ext://sys.stderr",
            }
        },
        "loggers": {
            "uvicorn": {"handlers": ["line"], "level": "WARNING", "propagate": False},
            "uvicorn.error": {"level": "WARNING"},
            "uvicorn.access": {"handlers": [], "level": "CRITICAL", "propagate": False},
        },
    }


def serve(app, sock: socket.socket, limits, say: Callable[[str], None]) -> None:
    """Serve ``app`` on the listening ``sock`` until Ctrl-C (which returns normally)."""
    protocol = type(
        "StudyProtocol", (TimedH11Protocol,), {"head_timeout": limits.header_timeout_seconds}
    )
    config = uvicorn.Config(
        app,
        http=protocol,
        lifespan="off",
        log_config=_logging(say),
        access_log=False,
        timeout_keep_alive=limits.keep_alive_seconds,
        limit_concurrency=CONNECTIONS,
        backlog=BACKLOG,
        h11_max_incomplete_event_size=HEAD_BYTES,
        server_header=False,
        proxy_headers=True,
    )
    server = uvicorn.Server(config)
    try:
        server.run(sockets=[sock])
    except KeyboardInterrupt:
        pass
    finally:
        sock.close()
        logging.getLogger("uvicorn").handlers.clear()
