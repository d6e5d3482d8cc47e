"""What stands between the study's application and the network.

:class:`Guard` wraps the ASGI application and, for every request:

- refuses request heads over 16 KiB (431);
- answers only requests that name the study: a ``Host`` the study is reached by (its
  ``--base-url``, or the address it listens on), else 403 ("misdirected"); a call that changes
  something (a ``POST``) from another site's page (an ``Origin`` not the study's, or
  ``Sec-Fetch-Site: cross-site``) is refused with 403;
- adds the headers every answer carries: a content security policy that lets the page load
  nothing but its own scripts, styles and pictures (and be framed only by MTurk, for an MTurk
  study), ``nosniff``, no referrer (a participant's link never leaks to another site), and
  ``no-store``;
- turns any error the application did not answer into a 500 with a message, and writes the
  traceback to ``DIR/errors.log`` with one line on the researcher's terminal: never a traceback
  there.

:class:`Buckets` keeps the rate limits: a token bucket per participant (calls per second, with a
burst) and per address (joins per minute).
"""

from __future__ import annotations

import json
import sys
import time
import traceback
from collections.abc import Callable
from datetime import datetime, timezone
from pathlib import Path
from typing import IO, Any

__all__ = ["Guard", "Buckets", "json_error"]

Scope = dict[str, Any]
MTURK_ORIGINS = "https://www.mturk.com https://workersandbox.mturk.com"
HEAD_BYTES = 16 * 1024
"""The most bytes of a request's headers; more are refused with 431."""


def policy(framed_by_mturk: bool) -> str:
    outside = MTURK_ORIGINS if framed_by_mturk else "'none'"
    return (
        "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self'; "
        f"connect-src 'self'; base-uri 'none'; form-action {outside}; "
        f"frame-ancestors {outside}"
    )


async def json_error(send, status: int, message: str, close: bool = False) -> None:
    """Send ``{"error": message}`` with ``status``, straight through ASGI."""
    body = json.dumps({"error": message}).encode("utf-8")
    headers = [
        (b"content-type", b"application/json; charset=utf-8"),
        (b"content-length", str(len(body)).encode()),
    ]
    if close:
        headers.append((b"connection", b"close"))
    await send({"type": "http.response.start", "status": status, "headers": headers})
    await send({"type": "http.response.body", "body": body})


class Buckets:
    """Token buckets by key: ``rate`` tokens a second up to ``burst``; :meth:`take` says
    whether a call may go on. Used from the event loop's thread only, so it needs no lock."""

    def __init__(self, rate: float, burst: float, most: int = 100_000) -> None:
        self.rate, self.burst, self.most = rate, burst, most
        self._buckets: dict[str, tuple[float, float]] = {}

    def take(self, key: str, clock: float | None = None) -> float:
        """0 when the call may go on, else the seconds until it may."""
        clock = time.monotonic() if clock is None else clock
        tokens, last = self._buckets.get(key, (self.burst, clock))
        tokens = min(self.burst, tokens + (clock - last) * self.rate)
        if tokens < 1:
            self._buckets[key] = (tokens, clock)
            return (1 - tokens) / self.rate
        if len(self._buckets) >= self.most and key not in self._buckets:
            self._forget(clock)
        self._buckets[key] = (tokens - 1, clock)
        return 0.0

    def _forget(self, clock: float) -> None:
        """Drop the buckets that have filled up again (they hold nothing to remember)."""
        full = [
            key
            for key, (tokens, last) in self._buckets.items()
            if tokens + (clock - last) * self.rate >= self.burst
        ]
        for key in full:
            del self._buckets[key]


class Guard:
    """The study's application behind its checks (see the module docstring).

    Parameters
    ----------
    app : ASGI application
    hosts : set of str
        The ``Host`` values (``name`` or ``name:port``) the study answers.
    origins : set of str
        The origins (``scheme://host[:port]``) whose pages may call it.
    framed_by_mturk : bool
        An MTurk study's pages are shown in MTurk's frame and submit to it.
    log : path
        Where tracebacks go.
    say : callable
        One line on the researcher's terminal.
    """

    def __init__(
        self,
        app,
        hosts: set[str],
        origins: set[str],
        framed_by_mturk: bool,
        log: Path,
        say: Callable[[str], None] | None = None,
        stderr: IO[str] | None = None,
    ) -> None:
        self.app, self.hosts, self.origins, self.log = app, hosts, origins, log
        stream = stderr if stderr is not None else sys.stderr
        self.say = say or (lambda text: print(text, file=stream, flush=True))
        self.headers = [
            (b"content-security-policy", policy(framed_by_mturk).encode()),
            (b"x-content-type-options", b"nosniff"),
            (b"referrer-policy", b"no-referrer"),
            (b"cross-origin-resource-policy", b"same-origin"),
        ]
        if not framed_by_mturk:
            self.headers.append((b"x-frame-options", b"DENY"))

    def _refusal(self, scope: Scope) -> tuple[int, str] | None:
        headers: dict[str, str] = {}
        size = 0
        for name, value in scope.get("headers", ()):
            headers.setdefault(name.decode("latin-1"), value.decode("latin-1"))
            size += len(name) + len(value) + 4
        if size > HEAD_BYTES:
            return 431, f"a request's headers are at most {HEAD_BYTES} bytes"
        host = headers.get("host", "").lower()
        if host not in self.hosts:
            return 403, "this server answers requests for the study's own address only"
        if scope.get("method") not in ("GET", "HEAD"):
            origin = headers.get("origin")
            if origin is not None and origin.lower() not in self.origins:
                return 403, "calls from pages of other sites are refused"
            if headers.get("sec-fetch-site") == "cross-site":
                return 403, "calls from pages of other sites are refused"
        return None

    async def __call__(self, scope: Scope, receive, send) -> None:
        if scope["type"] != "http":
            if scope["type"] == "lifespan":
                await self.app(scope, receive, send)
            return
        started = False

        async def send_guarded(message: dict) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
                names = {name for name, _ in message.get("headers", ())}
                extra = [header for header in self.headers if header[0] not in names]
                if b"cache-control" not in names:
                    extra.append((b"cache-control", b"no-store"))
                message = {**message, "headers": [*message.get("headers", ()), *extra]}
            await send(message)

        refusal = self._refusal(scope)
        if refusal is not None:
            await json_error(send_guarded, *refusal)
            return
        try:
            await self.app(scope, receive, send_guarded)
        except Exception as error:  # anything the application did not answer itself
            self._report(scope, error)
            if not started:
                await json_error(
                    send_guarded, 500, "the server failed to answer this call; it is logged"
                )

    def _report(self, scope: Scope, error: Exception) -> None:
        at = datetime.now(timezone.utc).isoformat(timespec="seconds")
        route = scope.get("route")
        where = f"{scope.get('method')} {getattr(route, 'path', None) or '(unrouted)'}"
        try:
            with open(self.log, "a", encoding="utf-8") as log:
                log.write(f"{at} {where}\n{traceback.format_exc()}\n")
            details = f"details in {self.log}"
        except OSError as problem:
            details = f"and {self.log} cannot be written ({problem.strerror})"
        self.say(f"error: {where} failed: {type(error).__name__}: {error} ({details})")
