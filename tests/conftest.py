"""The in-test plugins as a fixture."""

import pytest

from selros_core.registry import default_registry

from core_fixtures import TEST_PLUGINS


@pytest.fixture
def test_plugins():
    """The in-test plugins, registered in the process-wide registry the CLI uses."""
    registry = default_registry()
    for (kind, name), cls in TEST_PLUGINS.items():
        registry.add(kind, name, cls)
    return registry
