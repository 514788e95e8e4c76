"""HTTP layer: thin routers that parse, call the rooms, and render."""
