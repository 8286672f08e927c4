"""Registers the litellm backend (imports neither litellm nor the backend module)."""

from selros_core.hookspecs import hookimpl
from selros_core.registry import PluginSpec


@hookimpl
def selros_plugins() -> list[PluginSpec]:
    return [
        PluginSpec("backend", "litellm", "selros_litellm.backend:LiteLLMBackend",
                   "any LLM litellm speaks (OpenAI, Anthropic, Ollama, vLLM, OpenAI-compatible); keys from the environment"),
    ]
