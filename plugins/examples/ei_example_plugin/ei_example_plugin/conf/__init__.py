"""Hydra configs of the example plugins, added to ei-run's search path by ``hydra_plugins.ei_example_plugin``.

It is a package so that ``pkg://ei_example_plugin.conf`` resolves and the YAML files ship as package data.
"""
