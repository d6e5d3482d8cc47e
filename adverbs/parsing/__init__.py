"""From text to readings: typed tokens, tagging, an LALR(1) table over category terminals, the
driver loop, diagnostics for refused phrases, and a reference CKY parser to check them against."""
