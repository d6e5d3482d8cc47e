"""Files people keep: append-only journals that survive an interruption, one writer per file,
and what kind a file is, so that no command writes over a file of another kind."""
