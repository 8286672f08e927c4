"""The litellm backend against a real OpenAI-compatible HTTP server on 127.0.0.1."""

from __future__ import annotations

import time

import pytest

from selros_core import Completion, CompletionRequest, Message, SelrosError

SCHEMA = {"type": "object", "properties": {"labels": {"type": "object", "additionalProperties": {"type": "string"}}},
          "required": ["labels"]}


def ask(text: str, schema: dict | None = None) -> CompletionRequest:
    return CompletionRequest(messages=[Message(role="system", content="You label rooms."),
                                       Message(role="user", content=text)],
                             response_schema=schema, schema_name="room_labels")


def test_answer_carries_text_model_usage_and_the_request_as_sent(chat_server, make_backend, api_key):
    backend = make_backend(temperature=0.2, max_tokens=300)
    completion = backend.complete(ask("Room 1 has a bed."))

    assert completion.text == "echo: Room 1 has a bed."
    assert completion.model == "test-model"
    assert (completion.prompt_tokens, completion.completion_tokens) == (11, 7)
    assert completion.cost_usd == 0.0  # a model without a known price
    assert completion.latency_s > 0.0
    [request] = chat_server.requests
    assert request.path == "/v1/chat/completions"
    assert request.headers["authorization"] == f"Bearer {api_key}"
    assert request.body["model"] == "test-model"
    assert request.body["messages"] == [{"role": "system", "content": "You label rooms."},
                                        {"role": "user", "content": "Room 1 has a bed."}]
    assert request.body["temperature"] == 0.2
    assert request.body["max_tokens"] == 300
    assert "response_format" not in request.body


def test_cost_uses_litellms_price_of_a_known_model(chat_server, make_backend):
    import litellm

    backend = make_backend(model="openai/gpt-4o-mini")
    completion = backend.complete(ask("Room 2 has a sofa."))

    price = litellm.model_cost["gpt-4o-mini"]
    expected = 11 * price["input_cost_per_token"] + 7 * price["output_cost_per_token"]
    assert completion.cost_usd == pytest.approx(expected, rel=1e-6)
    assert completion.cost_usd > 0.0


def test_model_can_come_from_an_environment_variable(chat_server, make_backend, monkeypatch):
    monkeypatch.setenv("SELROS_LLM_MODEL", "openai/model-from-env")
    backend = make_backend(model=None, model_env="SELROS_LLM_MODEL")
    backend.complete(ask("hello"))

    assert backend.model == "openai/model-from-env"
    assert chat_server.requests[0].body["model"] == "model-from-env"


def test_provider_options_reach_the_server(chat_server, make_backend):
    make_backend(provider_options={"top_p": 0.5, "seed": 7, "extra_headers": {"X-Selros-Run": "r42"}}
                 ).complete(ask("hello"))

    [request] = chat_server.requests
    assert (request.body["top_p"], request.body["seed"]) == (0.5, 7)
    assert request.headers["x-selros-run"] == "r42"


def test_structured_output_sends_the_json_schema(chat_server, make_backend):
    backend = make_backend(structured_output="on")
    assert backend.supports_schema is True
    backend.complete(ask("Label the rooms.", schema=SCHEMA))

    response_format = chat_server.requests[0].body["response_format"]
    assert response_format["type"] == "json_schema"
    assert response_format["json_schema"]["name"] == "room_labels"
    assert response_format["json_schema"]["schema"] == SCHEMA
    assert response_format["json_schema"]["strict"] is False


@pytest.mark.parametrize(("model", "mode", "expected"), [
    ("openai/test-model", "auto", False),   # litellm knows nothing about this model
    ("openai/gpt-4o-mini", "auto", True),   # litellm's model table says it supports JSON schemas
    ("openai/gpt-4o-mini", "off", False),
    ("openai/test-model", "on", True),
])
def test_structured_output_mode_decides_whether_the_schema_is_sent(chat_server, make_backend, model, mode, expected):
    backend = make_backend(model=model, structured_output=mode)
    backend.complete(ask("Label the rooms.", schema=SCHEMA))

    assert backend.supports_schema is expected
    assert ("response_format" in chat_server.requests[0].body) is expected


def test_anthropic_gets_its_own_protocol_with_the_schema_as_a_forced_tool(chat_server, make_backend, api_key):
    import litellm

    backend = make_backend(model="anthropic/claude-sonnet-4-5", api_base=chat_server.api_base.removesuffix("/v1"))
    completion = backend.complete(ask("Room 3 has a fridge.", schema=SCHEMA))

    [request] = chat_server.requests
    assert request.path == "/v1/messages"
    assert request.headers["x-api-key"] == api_key
    assert request.body["system"][0]["text"] == "You label rooms."
    [tool] = request.body["tools"]
    assert tool["input_schema"] == SCHEMA and request.body["tool_choice"]["name"] == tool["name"]
    assert completion.text == "echo: Room 3 has a fridge."
    assert (completion.prompt_tokens, completion.completion_tokens) == (20, 9)
    price = litellm.model_cost["claude-sonnet-4-5"]
    assert completion.cost_usd == pytest.approx(20 * price["input_cost_per_token"] + 9 * price["output_cost_per_token"])


def test_ollama_gets_its_own_protocol_with_the_schema_as_format(chat_server, make_backend):
    backend = make_backend(model="ollama_chat/llama3.1", api_base=chat_server.api_base.removesuffix("/v1"),
                           api_key_env=None, structured_output="on", temperature=0.0, max_tokens=100)
    completion = backend.complete(ask("Room 4 has a bathtub.", schema=SCHEMA))

    [request] = chat_server.requests
    assert request.path == "/api/chat"
    assert request.body["format"] == SCHEMA
    assert request.body["options"] == {"temperature": 0.0, "num_predict": 100}
    assert completion.text == "echo: Room 4 has a bathtub."
    assert (completion.prompt_tokens, completion.completion_tokens, completion.cost_usd) == (12, 5, 0.0)


@pytest.mark.parametrize("reply", [
    {"body": b"<html>this is not json</html>"},
    {"body": {"id": "x", "object": "chat.completion", "created": 1, "model": "test-model"}},
    {"body": {"id": "x", "object": "chat.completion", "created": 1, "model": "test-model", "choices": []}},
    {"body": {"id": "x", "object": "chat.completion", "created": 1, "model": "test-model",
              "choices": [{"index": 0, "message": {"role": "assistant", "content": None}, "finish_reason": "stop"}]}},
], ids=["non-json", "missing-choices", "empty-choices", "no-content"])
def test_malformed_answers_are_retried_then_reported_clearly(chat_server, make_backend, reply):
    chat_server.responder = lambda body: chat_server.reply(**reply)
    backend = make_backend(retries=1)

    with pytest.raises(SelrosError) as caught:
        backend.complete(ask("hello"))

    message = str(caught.value)
    assert len(chat_server.requests) == 2
    assert "'openai/test-model'" in message and chat_server.api_base in message
    assert "after 2 attempts" in message
    assert "malformed answer" in message or "no valid answer" in message
    assert "check that api_base points at a running server" in message


def test_a_malformed_answer_then_a_good_one_succeeds(chat_server, make_backend):
    chat_server.script = [chat_server.reply(body=b"{not json")]
    completion = make_backend(retries=1).complete(ask("second try"))

    assert completion.text == "echo: second try"
    assert len(chat_server.requests) == 2


def test_timeouts_are_retried_then_reported(chat_server, make_backend):
    chat_server.responder = lambda body: chat_server.answer("too late", delay_s=3.0)
    backend = make_backend(timeout_s=0.3, retries=1)

    started = time.monotonic()
    with pytest.raises(SelrosError) as caught:
        backend.complete(ask("hello"))
    elapsed = time.monotonic() - started

    assert len(chat_server.requests) == 2
    assert "after 2 attempts" in str(caught.value)
    assert "timeout_s = 0.3 s" in str(caught.value)
    assert 0.6 <= elapsed < 5.5  # two attempts of 0.3 s, not two of the server's 3 s


def test_http_429_waits_for_retry_after_then_succeeds(chat_server, make_backend):
    chat_server.script = [chat_server.reply(status=429, body={"error": {"message": "slow down"}},
                                            headers={"Retry-After": "0.4"})]
    completion = make_backend(retries=1, backoff_s=0.01).complete(ask("patience"))

    assert completion.text == "echo: patience"
    first, second = chat_server.starts()
    assert second - first >= 0.4


def test_http_500_is_retried_with_exponential_backoff_then_succeeds(chat_server, make_backend):
    failure = chat_server.reply(status=500, body={"error": {"message": "internal failure"}})
    chat_server.script = [failure, failure]
    completion = make_backend(retries=2, backoff_s=0.1).complete(ask("third time lucky"))

    assert completion.text == "echo: third time lucky"
    first, second, third = chat_server.starts()
    assert second - first >= 0.1
    assert third - second >= 0.2


def test_persistent_http_500_names_the_status_after_all_retries(chat_server, make_backend):
    chat_server.responder = lambda body: chat_server.reply(status=503, body={"error": {"message": "overloaded"}})
    with pytest.raises(SelrosError) as caught:
        make_backend(retries=2).complete(ask("hello"))

    assert len(chat_server.requests) == 3
    assert "after 3 attempts: HTTP 503 (overloaded)" in str(caught.value)


def test_a_refused_key_is_not_retried_and_names_the_variable_not_the_key(chat_server, make_backend, api_key):
    chat_server.responder = lambda body: chat_server.reply(
        status=401, body={"error": {"message": f"invalid key Bearer {api_key}"}})
    with pytest.raises(SelrosError) as caught:
        make_backend(retries=3).complete(ask("hello"))

    message = str(caught.value)
    assert len(chat_server.requests) == 1
    assert "HTTP 401" in message and "not retried" in message
    assert "SELROS_TEST_LLM_KEY" in message
    assert api_key not in message and "***" in message


def test_a_missing_provider_key_is_an_error_before_any_request(chat_server, make_backend, monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    with pytest.raises(SelrosError) as caught:
        make_backend(api_key_env=None, retries=3)

    message = str(caught.value)
    assert chat_server.requests == []
    assert "no API key for model 'openai/test-model'" in message
    assert "export OPENAI_API_KEY" in message and "api_key_env" in message


def test_a_keyless_openai_compatible_server_works_as_hosted_vllm(chat_server, make_backend, monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    completion = make_backend(model="hosted_vllm/test-model", api_key_env=None).complete(ask("no key needed"))

    assert completion.text == "echo: no key needed"
    assert chat_server.requests[0].body["model"] == "test-model"


def test_a_provider_key_echoed_by_the_server_is_masked_too(chat_server, make_backend, monkeypatch):
    provider_key = "sk-provider-default-51e0"
    monkeypatch.setenv("OPENAI_API_KEY", provider_key)
    chat_server.responder = lambda body: chat_server.reply(status=400, body={"error": {"message": f"bad {provider_key}"}})
    with pytest.raises(SelrosError) as caught:
        make_backend(api_key_env=None).complete(ask("hello"))

    assert chat_server.requests[0].headers["authorization"] == f"Bearer {provider_key}"
    assert provider_key not in str(caught.value) and "HTTP 400 (bad ***)" in str(caught.value)


def test_the_key_never_appears_in_a_completion(chat_server, make_backend, api_key):
    completion = make_backend().complete(ask("hello"))

    assert chat_server.requests[0].headers["authorization"] == f"Bearer {api_key}"
    assert api_key not in completion.model_dump_json()


def test_complete_many_respects_the_concurrency_limit_and_keeps_order(chat_server, make_backend):
    chat_server.responder = lambda body: chat_server.answer("echo: " + body["messages"][-1]["content"], delay_s=0.15)
    backend = make_backend(concurrency=3)

    results = backend.complete_many([ask(f"room {n}") for n in range(8)])

    assert [r.text for r in results] == [f"echo: room {n}" for n in range(8)]
    assert chat_server.max_in_flight == 3


def test_complete_many_returns_a_failure_in_its_place(chat_server, make_backend):
    def answer(body):
        if body["messages"][-1]["content"] == "bad":
            return chat_server.reply(status=400, body={"error": {"message": "unsupported request"}})
        return chat_server.answer("fine")

    chat_server.responder = answer
    results = make_backend(concurrency=2).complete_many([ask("good"), ask("bad"), ask("good")])

    assert [type(r) for r in results] == [Completion, SelrosError, Completion]
    assert "HTTP 400 (unsupported request)" in str(results[1])


def test_requests_per_minute_spaces_the_request_starts(chat_server, make_backend):
    backend = make_backend(concurrency=4, requests_per_minute=200)  # one start every 0.3 s
    backend.complete(ask("warm-up"))  # litellm's first call in a process takes longer than the others

    backend.complete_many([ask(f"room {n}") for n in range(4)])

    starts = chat_server.starts()[1:]
    gaps = [later - earlier for earlier, later in zip(starts, starts[1:])]
    assert min(gaps) >= 0.2  # 0.3 s less the jitter between a start and its arrival
    assert starts[-1] - starts[0] >= 0.85
