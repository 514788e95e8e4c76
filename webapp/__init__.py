"""Touchline: a dashboard for RoboCup SPL matches modelled as an OperA agent organisation."""

from pathlib import Path

# The product's design keeps templates/, static/ and migrations/ beside the package (see docs/layout.md).
PROJECT_ROOT = Path(__file__).resolve().parent.parent
