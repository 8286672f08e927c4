"""Recipe parameters of the litellm backend: one clear error for each mistake, no secret echoed."""

from __future__ import annotations

import pytest

from selros_core import SelrosError
from selros_core.registry import Registry


@pytest.fixture(scope="module")
def registry() -> Registry:
    return Registry()


def build(registry: Registry, **params):
    return registry.create("backend", "litellm", params, where="backend.params")


@pytest.mark.parametrize(("params", "expected"), [
    ({}, "give exactly one of model"),
    ({"model": "openai/gpt-4o-mini", "model_env": "SELROS_LLM_MODEL"}, "give exactly one of model"),
    ({"model": "openai/gpt-4o-mini", "temprature": 0.3}, "backend.params.temprature: unknown key; valid keys: model,"),
    ({"model": "openai/gpt-4o-mini", "structured_output": "yes"},
     "backend.params.structured_output: Input should be 'auto', 'on' or 'off'"),
    ({"model": "openai/gpt-4o-mini", "concurrency": 0}, "backend.params.concurrency: Input should be greater than or "
                                                        "equal to 1"),
    ({"model": "openai/gpt-4o-mini", "provider_options": {"api_key": "abc"}}, "use api_key_env instead"),
    ({"model": "openai/gpt-4o-mini", "provider_options": {"timeout": 3}}, "use timeout_s instead"),
    ({"model": "openai/gpt-4o-mini", "provider_options": {"aws_secret_access_key": "abc"}}, "looks like a secret"),
    ({"model": "openai/gpt-4o-mini", "provider_options": {"aws_session_token": "abc"}}, "looks like a secret"),
    ({"model": "openai/gpt-4o-mini", "provider_options": {"extra_headers": {"X-Api-Key": "abc"}}},
     "header 'X-Api-Key' looks like a secret"),
])
def test_bad_parameters_get_one_clear_error(registry, params, expected):
    with pytest.raises(SelrosError) as caught:
        build(registry, **params)
    assert expected in str(caught.value)


def test_token_counts_are_options_not_secrets(chat_server, make_backend):
    from selros_core import CompletionRequest, Message

    backend = make_backend(provider_options={"max_completion_tokens": 4000, "top_logprobs": 2}, max_tokens=None)
    backend.complete(CompletionRequest(messages=[Message(role="user", content="Room 1 has a bed.")]))
    body = chat_server.requests[0].body
    assert (body["max_completion_tokens"], body["top_logprobs"]) == (4000, 2)


def test_a_key_given_where_a_variable_name_belongs_is_refused_without_echoing_it(registry):
    pasted_key = "sk-live-9d8c7b6a5f4e"
    with pytest.raises(SelrosError) as caught:
        build(registry, model="openai/gpt-4o-mini", api_key_env=pasted_key)

    assert "backend.params.api_key_env" in str(caught.value)
    assert "NAME of an environment variable" in str(caught.value)
    assert pasted_key not in str(caught.value)


def test_an_unset_model_variable_is_named(registry, monkeypatch):
    monkeypatch.delenv("SELROS_LLM_MODEL", raising=False)
    with pytest.raises(SelrosError, match="environment variable SELROS_LLM_MODEL \\(model_env\\) is not set"):
        build(registry, model_env="SELROS_LLM_MODEL")


def test_an_unset_key_variable_is_named(registry, monkeypatch):
    monkeypatch.delenv("SELROS_MISSING_KEY", raising=False)
    with pytest.raises(SelrosError, match="environment variable SELROS_MISSING_KEY \\(api_key_env\\) is not set"):
        build(registry, model="openai/gpt-4o-mini", api_key_env="SELROS_MISSING_KEY")


def test_every_parameter_has_a_default_and_a_description(registry):
    params_model = registry.load_class("backend", "litellm").Params
    for name, field in params_model.model_fields.items():
        assert field.description, name
        assert not field.is_required(), name
