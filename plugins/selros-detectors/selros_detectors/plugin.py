"""Entry point of the selros-detectors distribution (imports nothing heavy: torch loads on first detection)."""

from selros_core.hookspecs import hookimpl
from selros_core.registry import PluginSpec


@hookimpl
def selros_plugins() -> list[PluginSpec]:
    return [
        PluginSpec("detector", "owlvit", "selros_detectors.owlvit:OwlVitDetector",
                   "OWL-ViT open-vocabulary detection on rendered RGB frames (transformers, local weights)"),
    ]
