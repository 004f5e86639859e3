"""Hydra side of the example plugin package: a search-path plugin for its configs."""
