"""What a person reads and types: the line reader every prompt uses, the history it keeps, and
printers for readings, errors and grammars that return strings."""
