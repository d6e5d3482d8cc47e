"""The study's pages and calls: a Starlette application.

Pages (static files of the package; the script fills them from the calls):

- ``GET /`` (with the platform's parameters): the entry page, which joins
  (``POST /join {"query": {...}}``) and goes to the participant's own page, or shows MTurk's
  preview;
- ``GET /p/TOKEN/``: the participant's page; ``TOKEN`` is the unguessable part of their link.

Calls of a participant's page (JSON; ``shown`` is the version of the page being answered, and a
call about another is answered 409):

- ``GET state``: what the page shows; ``GET picture/DIGEST?s=SIGNATURE``: a picture, at the
  address the state gave this participant's page (signed for their link, so the address works
  under no other link);
- ``POST check {"text"}``: how the grammar reads a phrase being typed;
- ``POST consent {"agree", "shown"}``, ``POST answer {"text", "shown"}``,
  ``POST same {"shown"}``, ``POST undo {"shown"}``.

The researcher's view, ``GET /researcher/SECRET/`` (text) and ``.../status.json``, needs the
secret ``adverbs study serve`` prints.

Every body is read within the study's limits: at most :data:`LONGEST_BODY` bytes (413), within
``body_timeout_seconds`` (408), UTF-8 (400), JSON within
:func:`adverbs.io.bounded_json.loads`'s bounds (400: nesting, huge numbers, repeated keys), an
object with fields of the right types (400: ``"shown": true`` is no version); text holding a
lone surrogate is refused (400). A phrase longer than ``max_phrase_length`` is a rejected
attempt, kept cut to that length. Calls beyond a participant's rate get 429. The work of a call
(the store, the grammar) runs in the thread pool, each thread with its own store connection.
"""

from __future__ import annotations

import asyncio
import re
import secrets
from typing import Any

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.exceptions import HTTPException
from starlette.requests import Request
from starlette.responses import JSONResponse, PlainTextResponse, Response
from starlette.routing import Route

from adverbs.io.bounded_json import BoundedJSONError, Unreadable, loads
from adverbs.skills.human.answers import interpret
from adverbs.skills.human.web.app import check_phrase
from adverbs.skills.human.web.pages import static_bytes
from adverbs.skills.study.guard import Buckets
from adverbs.skills.study.participants import Refusal, Study
from adverbs.skills.study.platforms import ArrivalError, arrival
from adverbs.skills.study.status import status_json, status_text

__all__ = ["make_app", "LONGEST_BODY"]

LONGEST_BODY = 16 * 1024
"""The longest body of a call, in bytes; a longer one is refused with 413."""
TOKEN = re.compile(r"[A-Za-z0-9_-]{20,64}")
STATIC = {
    "entry.html": ("adverbs.skills.study", "text/html; charset=utf-8"),
    "study.html": ("adverbs.skills.study", "text/html; charset=utf-8"),
    "study.js": ("adverbs.skills.study", "text/javascript; charset=utf-8"),
    "study.css": ("adverbs.skills.study", "text/css; charset=utf-8"),
    "phrase.js": ("adverbs.skills.human.web", "text/javascript; charset=utf-8"),
    "page.css": ("adverbs.skills.human.web", "text/css; charset=utf-8"),
    "icon.svg": ("adverbs.skills.human.web", "image/svg+xml"),
}
HELP = (
    "Say how the second execution differs from the first with the words under the picture "
    "and press Enter; Same if you see no difference worth a word; Undo takes back your last "
    "answer. To stop, close the page: your link brings you back where you were."
)


def _static(name: str) -> Response:
    package, kind = STATIC[name]
    data = static_bytes(package, name)
    return Response(data, media_type=kind, headers={"cache-control": "no-cache"})


class BadCall(Exception):
    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status, self.message = status, message


def _refused(error: Refusal | BadCall) -> JSONResponse:
    body = getattr(error, "body", {})
    headers = {"connection": "close"} if error.status in (408, 413) else None
    return JSONResponse({"error": error.message, **body}, error.status, headers=headers)


async def read_json(request: Request, timeout: float) -> dict[str, Any]:
    """The call's body: a JSON object within the bounds, or :class:`BadCall`."""
    if request.headers.get("content-type", "").split(";")[0].strip() != "application/json":
        raise BadCall(415, "a call is a JSON POST (Content-Type: application/json)")
    length = request.headers.get("content-length")
    if length is not None and (not length.isdigit() or int(length) > LONGEST_BODY):
        raise BadCall(413, f"a call's body is at most {LONGEST_BODY} bytes")
    chunks, size = [], 0

    async def receive() -> None:
        nonlocal size
        async for chunk in request.stream():
            size += len(chunk)
            if size > LONGEST_BODY:
                raise BadCall(413, f"a call's body is at most {LONGEST_BODY} bytes")
            chunks.append(chunk)

    try:
        await asyncio.wait_for(receive(), timeout)
    except asyncio.TimeoutError:
        raise BadCall(408, f"the call's body did not arrive within {timeout:g} s") from None
    try:
        text = b"".join(chunks).decode("utf-8")
        body = loads(text, max_depth=4)
    except UnicodeDecodeError:
        raise BadCall(400, "the call is not UTF-8 text") from None
    except BoundedJSONError as error:
        raise BadCall(400, f"the call is not JSON within bounds: {error}") from None
    if not isinstance(body, dict):
        raise BadCall(400, "a call's body is a JSON object")
    return body


def _text(body: dict[str, Any], key: str = "text") -> str:
    value = body.get(key, "")
    if not isinstance(value, str):
        raise BadCall(400, f"{key!r} must be text")
    try:
        value.encode("utf-8")
    except UnicodeEncodeError:
        raise BadCall(400, f"{key!r} holds a lone surrogate, which is no character") from None
    return value


def _shown(body: dict[str, Any]) -> int:
    value = body.get("shown")
    if isinstance(value, Unreadable):
        raise BadCall(400, f"'shown' must be the page's version, got {value.what}")
    if not isinstance(value, int) or isinstance(value, bool) or value < 0:
        raise BadCall(400, f"'shown' must be the page's version (a whole number), got {value!r}")
    return value


def make_app(study: Study, secret: str) -> Starlette:
    """The study's application (to be served behind :class:`adverbs.skills.study.guard.Guard`)."""
    limits = study.config.limits
    calls = Buckets(limits.requests_per_second, limits.burst)
    joins = Buckets(limits.joins_per_minute / 60.0, limits.joins_per_minute)

    def limited(buckets: Buckets, key: str, what: str) -> None:
        wait = buckets.take(key)
        if wait:
            raise BadCall(429, f"too many {what}; try again in {wait:.1f} s")

    def token_of(request: Request) -> str:
        token = request.path_params["token"]
        if not TOKEN.fullmatch(token):
            raise Refusal(404, "no participant has this link")
        limited(calls, token, "calls from this page")
        return token

    async def entry(request: Request) -> Response:
        return _static("entry.html")

    async def static(request: Request) -> Response:
        name = request.path_params["name"]
        if name not in STATIC or name.startswith("entry") or name == "study.html":
            raise Refusal(404, "nothing here")
        return _static(name)

    async def join(request: Request) -> Response:
        body = await read_json(request, limits.body_timeout_seconds)
        query = body.get("query", {})
        if not isinstance(query, dict):
            raise BadCall(400, "'query' must be an object of the link's parameters")
        try:
            arrived = arrival(study.config.platform, query)
        except ArrivalError as error:
            raise BadCall(400, str(error)) from None
        if arrived.preview:
            return JSONResponse({"preview": True, "state": study.preview()})
        client = request.client.host if request.client else "unknown"
        limited(joins, client, "new participants from this address")
        return JSONResponse(await run_in_threadpool(study.join, arrived))

    async def page(request: Request) -> Response:
        token = token_of(request)
        await run_in_threadpool(study.known, token)
        return _static("study.html")

    async def state(request: Request) -> Response:
        return JSONResponse(await run_in_threadpool(study.state, token_of(request)))

    async def picture(request: Request) -> Response:
        token, digest = token_of(request), request.path_params["digest"]
        image = study.picture(token, digest, request.query_params.get("s", ""))
        return Response(
            image,
            media_type="image/png",
            headers={"cache-control": "private, max-age=86400, immutable"},
        )

    async def preview_picture(request: Request) -> Response:
        image = study.preview_image()
        if image is None:
            raise Refusal(404, "no picture")
        return Response(image, media_type="image/png", headers={"cache-control": "max-age=600"})

    async def call(request: Request) -> Response:
        token, name = token_of(request), request.path_params["call"]
        body = await read_json(request, limits.body_timeout_seconds)
        if name == "check":
            text = _text(body)
            await run_in_threadpool(study.known, token)
            return JSONResponse(await run_in_threadpool(check_phrase, text, study.grammar))
        shown = _shown(body)
        if name == "consent":
            agree = body.get("agree")
            if not isinstance(agree, bool):
                raise BadCall(400, "'agree' must be true or false")
            return JSONResponse(await run_in_threadpool(study.consent, token, shown, agree))
        if name == "same":
            return JSONResponse(await run_in_threadpool(study.answer, token, shown, None, None))
        if name == "undo":
            return JSONResponse(await run_in_threadpool(study.undo, token, shown))
        if name == "answer":
            return JSONResponse(await run_in_threadpool(answer, token, shown, _text(body)))
        raise Refusal(404, "no such call")

    def answer(token: str, shown: int, text: str) -> dict[str, Any]:
        longest = limits.max_phrase_length
        if len(text) > longest:
            error = {
                "kind": "PhraseTooLongError",
                "message": f"a phrase is at most {longest} characters; this one has {len(text)}",
            }
            return study.reject(token, shown, text, error)
        if not text.strip():
            return {"result": {"kind": "empty"}, "state": study.state(token)}
        said = interpret(text, study.grammar)
        if said.kind == "rejected":
            return study.reject(token, shown, text, said.error)
        if said.kind == "same":
            return study.answer(token, shown, None, None)
        if said.kind == "undo":
            return study.undo(token, shown)
        if said.kind in ("help", "good", "quit"):
            return {"result": {"kind": said.kind}, "state": study.state(token, HELP)}
        return study.answer(token, shown, text.strip(), said.reading)

    async def researcher(request: Request) -> Response:
        _secret(request)
        return PlainTextResponse(
            await run_in_threadpool(status_text, study.config, study.store, study.grammar)
        )

    async def researcher_json(request: Request) -> Response:
        _secret(request)
        return JSONResponse(
            await run_in_threadpool(status_json, study.config, study.store, study.grammar)
        )

    def _secret(request: Request) -> None:
        given = request.path_params["secret"]
        if not secrets.compare_digest(given.encode("utf-8", "replace"), secret.encode()):
            raise Refusal(404, "nothing here")

    async def health(request: Request) -> Response:
        return JSONResponse({"ok": True})

    async def refused(request: Request, error: Exception) -> Response:
        assert isinstance(error, (Refusal, BadCall))
        return _refused(error)

    async def missing(request: Request, error: Exception) -> Response:
        status = getattr(error, "status_code", 404)
        messages = {404: "nothing here", 405: "this address takes no such method"}
        return JSONResponse({"error": messages.get(status, "refused")}, status)

    async def failed(request: Request, error: Exception) -> Response:
        return JSONResponse({"error": "the server failed to answer this call; it is logged"}, 500)

    routes = [
        Route("/", entry, methods=["GET"]),
        Route("/health", health, methods=["GET"]),
        Route("/static/{name}", static, methods=["GET"]),
        Route("/join", join, methods=["POST"]),
        Route("/preview/picture", preview_picture, methods=["GET"]),
        Route("/p/{token}/", page, methods=["GET"]),
        Route("/p/{token}/state", state, methods=["GET"]),
        Route("/p/{token}/picture/{digest}", picture, methods=["GET"]),
        Route("/p/{token}/{call}", call, methods=["POST"]),
        Route("/researcher/{secret}/", researcher, methods=["GET"]),
        Route("/researcher/{secret}/status.json", researcher_json, methods=["GET"]),
    ]
    return Starlette(
        routes=routes,
        exception_handlers={
            Refusal: refused,
            BadCall: refused,
            HTTPException: missing,
            Exception: failed,
        },
    )
