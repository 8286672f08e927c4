"""The pluggy hook through which every distribution, the core included, registers plugins."""

from __future__ import annotations

import pluggy

PROJECT = "selros"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


@hookspec
def selros_plugins() -> list:
    """Return the PluginSpec entries this distribution provides."""
