"""Files written whole or not at all, JSON read within bounds, and output paths checked before
the work whose results they will hold: the lowest layer of the toolkit, above its errors."""
