# The checks CI runs before the tests (.ci/run), on each commit: pip install pre-commit, then
# pre-commit install. The versions are those of the lint extra in pyproject.toml; change both
# together.
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.7
    hooks:
      - id: ruff-check
      - id: ruff-format
  # mypy checks the installed package, with the project's own virtual environment (its
  # dependencies, and the lint extra's mypy and stubs): in the checkout, mypy cannot follow
  # skills/ and grammars/ to adverbs.skills and adverbs.grammars (docs/contributing.md). So the
  # hook is the project's script, not mypy in an environment of pre-commit's own, and it needs
  # .venv made as docs/contributing.md says (a strict editable install with the test and lint
  # extras).
  - repo: local
    hooks:
      - id: mypy
        name: mypy (the installed package, mypy 2.4.1 of the lint extra)
        entry: bash .ci/typecheck
        language: system
        types: [python]
        pass_filenames: false
