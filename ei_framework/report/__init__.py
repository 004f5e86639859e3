"""Experiment reporting: results tables, figures, area-under-curve and learned-parameter summaries."""
