"""SeLRoS LLM backend ``litellm``: hosted and local LLMs through the litellm library.

Importing this package does not import litellm; the backend class imports it when built.
"""
