"""The HTTP side of the web pages: the standard library's threading server on 127.0.0.1.

One :class:`PageServer` serves one application (:mod:`~adverbs.skills.human.web.label_app` or
:mod:`~adverbs.skills.human.web.teach_app`): its static pages, scripts and styles from the
package's ``static`` folder, and its JSON calls. The server listens on 127.0.0.1 only and
answers only requests that name it: a ``Host`` other than ``127.0.0.1:PORT`` or
``localhost:PORT`` (a page of another site reaching it through a name that resolves here) or an
``Origin`` or ``Sec-Fetch-Site`` of another site is refused with 403, and a call that changes
something must be a JSON ``POST``, which another site's page cannot send without the browser
asking first (and this server never allows it). Every answer carries a content security policy
that lets the page load nothing but its own scripts, styles and pictures, and no page is built
from text: the scripts put every text they receive into the page as text
(``textContent``), never as markup.

An application is an object with ``route(method, parts, query, body) -> Answer``, where
``parts`` are the path's segments and ``body`` the decoded JSON of a ``POST``; it raises
:class:`NotFound` for a path it does not serve.
"""

from __future__ import annotations

import json
import threading
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any
from urllib.parse import parse_qs, unquote, urlsplit

from adverbs.skills.core.errors import SkillError
from adverbs.skills.human.web.pages import static_bytes

__all__ = ["PageServer", "Answer", "NotFound", "WebError", "static_file", "STATIC_TYPES"]

LONGEST_BODY = 64 * 1024
STATIC_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".png": "image/png",
    ".svg": "image/svg+xml",
}
POLICY = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self'; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)


class WebError(SkillError):
    """The web page cannot be served (the port is taken, say)."""


class NotFound(Exception):
    """The application serves nothing at that path."""


@dataclass
class Answer:
    """One response: a status, a body and its type (JSON for a dict or list)."""

    body: Any
    status: int = 200
    content_type: str | None = None
    headers: dict[str, str] = field(default_factory=dict)

    def encoded(self) -> tuple[bytes, str]:
        if isinstance(self.body, (dict, list)):
            return (
                json.dumps(self.body, ensure_ascii=False).encode("utf-8"),
                "application/json; charset=utf-8",
            )
        if isinstance(self.body, str):
            return self.body.encode("utf-8"), self.content_type or "text/plain; charset=utf-8"
        return self.body, self.content_type or "application/octet-stream"


def static_file(name: str) -> Answer:
    """One of the package's page files (``label.html``, ``page.js``, ...); a page comes with its
    parts put in (:func:`~adverbs.skills.human.web.pages.page`)."""
    suffix = name[name.rfind(".") :] if "." in name else ""
    if "/" in name or name.startswith(".") or suffix not in STATIC_TYPES:
        raise NotFound(name)
    try:
        data = static_bytes("adverbs.skills.human.web", name)
    except (FileNotFoundError, IsADirectoryError, NotADirectoryError):
        raise NotFound(name) from None
    return Answer(data, content_type=STATIC_TYPES[suffix])


def redirect(location: str) -> Answer:
    return Answer("", status=303, headers={"Location": location})


class _Handler(BaseHTTPRequestHandler):
    server: PageServer
    protocol_version = "HTTP/1.1"
    server_version = "adverbs"
    sys_version = ""

    def log_message(self, format: str, *args) -> None:
        """Requests are not logged: the terminal is the researcher's."""

    def _refusal(self) -> str | None:
        """Why this request is refused (it comes from, or through, another site), if it is."""
        allowed = self.server.hosts
        if self.headers.get("Host") not in allowed:
            return "this server answers requests for 127.0.0.1 or localhost only"
        origin = self.headers.get("Origin")
        if origin is not None and origin not in {f"http://{host}" for host in allowed}:
            return "requests from pages of other sites are refused"
        if self.headers.get("Sec-Fetch-Site") == "cross-site":
            return "requests from pages of other sites are refused"
        return None

    def _send(self, answer: Answer) -> None:
        data, content_type = answer.encoded()
        self.send_response(answer.status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(data)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("Content-Security-Policy", POLICY)
        self.send_header("X-Content-Type-Options", "nosniff")
        self.send_header("Referrer-Policy", "no-referrer")
        self.send_header("Cross-Origin-Resource-Policy", "same-origin")
        for name, value in answer.headers.items():
            self.send_header(name, value)
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(data)

    def _handle(self, method: str) -> None:
        refusal = self._refusal()
        if refusal:
            self._send(Answer({"error": refusal}, status=403))
            return
        url = urlsplit(self.path)
        parts = [unquote(part) for part in url.path.split("/") if part]
        body = None
        if method == "POST":
            body = self._json_body()
            if isinstance(body, Answer):
                self._send(body)
                return
        try:
            answer = self.server.app.route(method, parts, parse_qs(url.query), body)
        except NotFound:
            answer = Answer({"error": "nothing here"}, status=404)
        self._send(answer)

    def _json_body(self) -> Any:
        """The request's JSON body, or the :class:`Answer` refusing it."""
        if self.headers.get("Content-Type", "").split(";")[0].strip() != "application/json":
            return Answer({"error": "a call is a JSON POST"}, status=415)
        try:
            length = int(self.headers.get("Content-Length", ""))
        except ValueError:
            return Answer({"error": "a call needs its Content-Length"}, status=411)
        if not 0 <= length <= LONGEST_BODY:
            self.close_connection = True
            return Answer({"error": "the call is too long"}, status=413)
        try:
            return json.loads(self.rfile.read(length).decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError):
            return Answer({"error": "the call is not JSON"}, status=400)

    def do_GET(self) -> None:
        self._handle("GET")

    def do_HEAD(self) -> None:
        self._handle("GET")

    def do_POST(self) -> None:
        self._handle("POST")


class PageServer(ThreadingHTTPServer):
    """Serves ``app`` on 127.0.0.1:``port`` (0: a free port), one thread per connection.

    Raises
    ------
    WebError
        The port cannot be listened on.
    """

    daemon_threads = True
    allow_reuse_address = True

    def __init__(self, app, port: int = 0) -> None:
        self.app = app
        try:
            super().__init__(("127.0.0.1", port), _Handler)
        except OSError as error:
            raise WebError(
                f"cannot listen on 127.0.0.1:{port} ({error.strerror or error}); "
                f"pass another --port, or --port 0 for a free one"
            ) from None
        self.port = self.server_address[1]
        self.hosts = {f"127.0.0.1:{self.port}", f"localhost:{self.port}"}
        self._thread: threading.Thread | None = None

    def url(self, path: str = "/") -> str:
        return f"http://127.0.0.1:{self.port}{path}"

    def start(self) -> None:
        """Serve in a thread of its own."""
        self._thread = threading.Thread(target=self.serve_forever, name="adverbs-web", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Stop serving and close the socket."""
        if self._thread is not None:
            self.shutdown()
            self._thread.join()
        self.server_close()
