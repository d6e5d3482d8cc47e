"""The algebra of the language: CCG categories, exact meanings, the combinators over both, and
derivations. Nothing here reads a file or a phrase."""
