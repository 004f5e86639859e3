"""The test suite, a package mirroring the source tree (``tests/sim`` tests ``ei_framework/sim``, ...).

Shared helpers are modules of their area, imported by full name: ``from tests.sim.simkit import
make_spec``. pytest imports with ``--import-mode=append`` (pyproject.toml), so this package is found
through the repository root at the end of ``sys.path`` while ``ei_framework`` is the installed one.
"""
