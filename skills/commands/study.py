"""The ``study`` sub-command: a labelling study people join from their own computers.

``adverbs study init DIR --task TASK [--platform prolific|mturk|link]``
    Write ``DIR/study.toml`` with every key, its default and a comment (see
    :mod:`adverbs.skills.study.init`); a study file there already is never overwritten.
``adverbs study serve DIR [--host H] [--port P] [--base-url URL]``
    Serve the study (see :mod:`adverbs.skills.study`): draw the pictures it lacks, print the
    link for the platform and the researcher's address, serve until Ctrl-C (exit status 0).
``adverbs study status DIR [--json]``
    Progress per participant and per pair, and exclusions.
``adverbs study export DIR --out OUT``
    One label file per participant, a pooled label file and CSV tables (see
    :mod:`adverbs.skills.study.export`).

Exit status 0, or 2 on a usage error, a malformed study file (with its line and column) or a
store that cannot be read.
"""

from __future__ import annotations

import ipaddress
import json
import sys
from pathlib import Path
from urllib.parse import urlsplit

from adverbs import load_grammar
from adverbs.cli.options import EXIT_OK, port_number
from adverbs.io.paths import check_output_directory
from adverbs.skills.commands import human as shared


def register_study(subparsers) -> None:
    study = subparsers.add_parser(
        "study",
        help="run a labelling study that participants join from their own computers",
        description="A labelling study as a folder: its study file (study.toml), its store "
        "(study.sqlite3) and its pictures. 'init' writes the study file, 'serve' serves the "
        "study until Ctrl-C, 'status' shows its progress, 'export' writes its label files. "
        "Exit status: 0, or 2 on a usage or file error.",
    )
    actions = study.add_subparsers(dest="action", metavar="ACTION")
    actions.required = True

    init = actions.add_parser("init", help="write DIR/study.toml with commented defaults")
    init.add_argument("folder", metavar="DIR", help="the study's folder (made if need be)")
    init.add_argument(
        "--task", required=True, metavar="TASK", help="the task ('adverbs tasks' lists them)"
    )
    init.add_argument(
        "--platform",
        choices=("prolific", "mturk", "link"),
        default="prolific",
        help="where participants come from (prolific)",
    )
    init.set_defaults(func=run_init, parser=init)

    serve = actions.add_parser("serve", help="serve the study until Ctrl-C")
    serve.add_argument("folder", metavar="DIR", help="the study's folder")
    serve.add_argument(
        "--host",
        default="127.0.0.1",
        help="the address to listen on (127.0.0.1; 0.0.0.0 for every address, with --base-url)",
    )
    serve.add_argument(
        "--port", type=port_number, default=8000, metavar="N", help="the port (8000; 0: a free one)"
    )
    serve.add_argument(
        "--base-url",
        metavar="URL",
        help="the study's public address, as participants reach it through a reverse proxy "
        "(e.g. https://study.example.org/); the links printed use it",
    )
    serve.set_defaults(func=run_serve, parser=serve)

    status = actions.add_parser("status", help="progress per participant and per pair")
    status.add_argument("folder", metavar="DIR", help="the study's folder")
    status.add_argument("--json", action="store_true", help="print JSON")
    status.set_defaults(func=run_status, parser=status)

    export = actions.add_parser("export", help="label files and CSV tables of the study")
    export.add_argument("folder", metavar="DIR", help="the study's folder")
    export.add_argument("--out", required=True, metavar="OUT", help="a new or empty folder")
    export.set_defaults(func=run_export, parser=export)


def _say(text: str = "") -> None:
    print(text, flush=True)


def _note(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def _opened(folder: str):
    """The study file, task and grammar of ``folder``, checked against one another."""
    from adverbs.skills.study.config import load_study
    from adverbs.skills.study.plan import check_against_task

    config = load_study(folder)
    task = shared.make_task(config.task)
    grammar = load_grammar(task.grammar)
    check_against_task(config, task, grammar)
    return config, task, grammar


def run_init(args) -> int:
    from adverbs.skills.study.init import write_study_file

    check_output_directory(args.folder, "DIR")
    task = shared.make_task(args.task)
    path = write_study_file(args.folder, task, load_grammar(task.grammar), args.platform)
    _say(
        f"wrote {path}: read it, change what your study needs, then 'adverbs study serve "
        f"{args.folder}'"
    )
    return EXIT_OK


def _base_url(args, port: int) -> str:
    if args.base_url:
        parts = urlsplit(args.base_url)
        if parts.scheme not in ("http", "https") or not parts.hostname or parts.query:
            args.parser.error(f"--base-url must be an http(s) address, got {args.base_url!r}")
        return args.base_url if args.base_url.endswith("/") else args.base_url + "/"
    try:
        loopback = args.host == "localhost" or ipaddress.ip_address(args.host).is_loopback
        wildcard = not loopback and ipaddress.ip_address(args.host).is_unspecified
    except ValueError:
        loopback, wildcard = False, False
    if wildcard:
        args.parser.error(
            f"--host {args.host} listens on every address: give --base-url, the address "
            f"participants reach the study by"
        )
    host = f"[{args.host}]" if ":" in args.host else args.host
    return f"http://{host}:{port}/"


def run_serve(args) -> int:
    from adverbs.skills.storage.file_lock import acquire, release
    from adverbs.skills.study.app import make_app
    from adverbs.skills.study.guard import Guard
    from adverbs.skills.study.participants import Study
    from adverbs.skills.study.pictures import draw_pictures
    from adverbs.skills.study.platforms import entry_link
    from adverbs.skills.study.server import allowed, listen, serve
    from adverbs.skills.study.store import StudyStore

    if args.base_url:
        _base_url(args, args.port)
    config, task, grammar = _opened(args.folder)
    fd, _ = acquire(config.path, hint="stop the server of this study first")
    try:
        store = StudyStore(config.folder)
        store.keep_plan(config)
        shelf = draw_pictures(
            config, task, progress=lambda done, of: _note(f"pictures: {done} of {of} drawn")
        )
        secret = store.researcher_secret()
        sock = listen(args.host, args.port)
        port = sock.getsockname()[1]
        base = _base_url(args, port)
        hosts, origins = allowed(args.base_url, args.host, port)
        study = Study(config, grammar, store, shelf)
        app = Guard(
            make_app(study, secret),
            hosts,
            origins,
            framed_by_mturk=config.platform.name == "mturk",
            log=config.folder / "errors.log",
        )
        _say(
            f"study {config.folder}: {task.name}, {config.pairs} pairs, "
            f"{config.pairs_per_participant} per participant"
        )
        _say(f"participants' link: {entry_link(config.platform, base)}")
        _say(f"researcher's view: {base}researcher/{secret}/")
        shown = f"[{args.host}]" if ":" in args.host else args.host
        _say(f"serving on http://{shown}:{port}/ (Ctrl-C stops)")
        serve(app, sock, config.limits, _note)
        participants, _, events = store.everything()
        answers = sum(1 for e in events if e["kind"] == "answer")
        _say(f"stopped: {len(participants)} participant(s), {answers} answer(s) in {store.path}")
        store.close()
    finally:
        release(fd, config.path)
    return EXIT_OK


def run_status(args) -> int:
    from adverbs.skills.study.config import load_study
    from adverbs.skills.study.status import status_json, status_text
    from adverbs.skills.study.store import STORE_FILE, StudyStore

    config = load_study(args.folder)
    grammar = load_grammar(shared.make_task(config.task).grammar)
    store = StudyStore(config.folder) if (config.folder / STORE_FILE).exists() else None
    if args.json:
        _say(json.dumps(status_json(config, store, grammar), indent=2))
    else:
        sys.stdout.write(status_text(config, store, grammar))
    if store is not None:
        store.close()
    return EXIT_OK


def run_export(args) -> int:
    from adverbs.skills.study.export import export_study
    from adverbs.skills.study.store import StudyStore

    check_output_directory(args.out, "--out")
    config, task, grammar = _opened(args.folder)
    store = StudyStore(config.folder, create=False)
    written = export_study(config, store, task, grammar, Path(args.out))
    store.close()
    files = written["label_files"]
    _say(
        f"wrote {len(files)} label file(s), pooled.jsonl ({written['pooled_pairs']} pairs), "
        f"answers.csv ({written['rows']} rows) and participants.csv to {args.out}"
    )
    return EXIT_OK
