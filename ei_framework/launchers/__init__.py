"""Glue for Hydra launcher plugins that a launcher config alone cannot express (see ``docs/scaling.md``)."""
