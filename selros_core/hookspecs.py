"""The pluggy hook through which every distribution, the core included, registers plugins."""

from __future__ import annotations

import pluggy

PROJECT = "selros"
PLUGIN_API_VERSION = 1
"""The plugin API this core provides; a hook module declares the one it was written for as SELROS_PLUGIN_API."""
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def selros_plugins() -> list:
    """Return the PluginSpec entries this distribution provides."""
