"""Markers of the plugin tests."""


def pytest_configure(config):
    config.addinivalue_line(
        "markers",
        "installs_package: pip-installs the example plugin package into the running environment "
        "(and uninstalls it afterwards if it was not installed before)",
    )
