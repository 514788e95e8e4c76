"""GameController 3 logs (YAML): read entry by entry, imported into a match, with the SPL's statistics."""
