"""Warehouse multi-robot coordination research framework."""

__version__ = "0.1.0"
