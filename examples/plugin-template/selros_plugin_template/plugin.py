"""Registration of this distribution's plugins (imports nothing heavy: classes load when a recipe uses them)."""

from selros_core import PluginSpec
from selros_core.hookspecs import hookimpl

SELROS_PLUGIN_API = 1  # the plugin API these plugins are written for


@hookimpl
def selros_plugins() -> list[PluginSpec]:
    return [PluginSpec("segmenter", "doorway-components", "selros_plugin_template.components:DoorwayComponents",
                       "free space cut at doorways: what stays apart after closing them, grown back")]
