"""Importers: SPL GameController status messages; later tracking data and the GameController bridge."""
