"""A real OpenAI-compatible chat-completions server on 127.0.0.1 for the litellm backend tests."""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

import pytest

TEST_KEY_VARIABLE = "SELROS_TEST_LLM_KEY"
TEST_KEY = "sk-selros-test-3f9a1c77e2"


@dataclass
class Reply:
    """One HTTP answer of the test server."""

    status: int = 200
    body: bytes | dict[str, Any] = b""
    headers: dict[str, str] = field(default_factory=dict)
    delay_s: float = 0.0


def chat_answer(text: str, prompt_tokens: int = 11, completion_tokens: int = 7, delay_s: float = 0.0) -> Reply:
    """A well-formed chat completion with usage figures, sent after ``delay_s`` seconds."""
    return Reply(delay_s=delay_s, body={
        "id": "chatcmpl-test", "object": "chat.completion", "created": 1700000000, "model": "test-model",
        "choices": [{"index": 0, "message": {"role": "assistant", "content": text}, "finish_reason": "stop"}],
        "usage": {"prompt_tokens": prompt_tokens, "completion_tokens": completion_tokens,
                  "total_tokens": prompt_tokens + completion_tokens},
    })


def echo_last_message(body: dict[str, Any]) -> Reply:
    """The default answer: 'echo: <last message>'."""
    return chat_answer("echo: " + body["messages"][-1]["content"])


def anthropic_echo(body: dict[str, Any]) -> Reply:
    """An Anthropic Messages API answer echoing the last message's text."""
    text = "echo: " + body["messages"][-1]["content"][0]["text"]
    return Reply(body={"id": "msg_test", "type": "message", "role": "assistant", "model": body["model"],
                       "content": [{"type": "text", "text": text}], "stop_reason": "end_turn",
                       "usage": {"input_tokens": 20, "output_tokens": 9}})


def ollama_echo(body: dict[str, Any]) -> Reply:
    """An Ollama /api/chat answer echoing the last message."""
    return Reply(body={"model": body["model"], "created_at": "2026-01-01T00:00:00Z", "done": True,
                       "message": {"role": "assistant", "content": "echo: " + body["messages"][-1]["content"]},
                       "done_reason": "stop", "prompt_eval_count": 12, "eval_count": 5})


PROTOCOL_RESPONDERS = {"/v1/messages": anthropic_echo, "/api/chat": ollama_echo}
"""Paths besides /v1/chat/completions the server speaks: Anthropic's and Ollama's native APIs."""


@dataclass
class ReceivedRequest:
    path: str
    headers: dict[str, str]
    body: dict[str, Any]
    started: float


class ChatServer:
    """Answers POST /v1/chat/completions: first from ``script`` (in order), then from ``responder``.

    It also speaks Anthropic's /v1/messages and Ollama's /api/chat (echoing the last message).

    Records every request and the most requests it ever handled at once.
    """

    reply = staticmethod(Reply)
    answer = staticmethod(chat_answer)

    def __init__(self) -> None:
        self.script: list[Reply] = []
        self.responder: Callable[[dict[str, Any]], Reply] = echo_last_message
        self.requests: list[ReceivedRequest] = []
        self.in_flight = 0
        self.max_in_flight = 0
        self._lock = threading.Lock()
        self._server = ThreadingHTTPServer(("127.0.0.1", 0), self._handler_class())
        self._server.daemon_threads = True
        self._server.block_on_close = False
        self._thread = threading.Thread(target=self._server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True)

    @property
    def api_base(self) -> str:
        return f"http://127.0.0.1:{self._server.server_address[1]}/v1"

    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        self._server.shutdown()
        self._server.server_close()

    def starts(self) -> list[float]:
        """Arrival times of the requests, in order."""
        return sorted(request.started for request in self.requests)

    def _answer(self, handler: BaseHTTPRequestHandler) -> None:
        length = int(handler.headers.get("Content-Length", 0))
        body = json.loads(handler.rfile.read(length) or b"{}")
        with self._lock:
            self.requests.append(ReceivedRequest(handler.path, {k.lower(): v for k, v in handler.headers.items()},
                                                 body, time.monotonic()))
            self.in_flight += 1
            self.max_in_flight = max(self.max_in_flight, self.in_flight)
            reply = self.script.pop(0) if self.script else None
        try:
            if reply is None:
                reply = PROTOCOL_RESPONDERS.get(handler.path, self.responder)(body)
            time.sleep(reply.delay_s)
            payload = json.dumps(reply.body).encode() if isinstance(reply.body, dict) else reply.body
            handler.send_response(reply.status)
            handler.send_header("Content-Type", "application/json")
            handler.send_header("Content-Length", str(len(payload)))
            for name, value in reply.headers.items():
                handler.send_header(name, value)
            handler.end_headers()
            handler.wfile.write(payload)
        except (BrokenPipeError, ConnectionResetError):
            pass  # the client gave up (a timeout test)
        finally:
            with self._lock:
                self.in_flight -= 1

    def _handler_class(self) -> type[BaseHTTPRequestHandler]:
        server = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def do_POST(self) -> None:  # noqa: N802 (http.server's naming)
                if self.path != "/v1/chat/completions" and self.path not in PROTOCOL_RESPONDERS:
                    self.send_error(404)
                    return
                server._answer(self)

            def log_message(self, format: str, *args: Any) -> None:  # noqa: A002
                return

        return Handler


@pytest.fixture
def chat_server() -> Iterator[ChatServer]:
    server = ChatServer()
    server.start()
    yield server
    server.stop()


@pytest.fixture
def api_key(monkeypatch: pytest.MonkeyPatch) -> str:
    """The test key, exported in the environment variable the backends are told to read."""
    monkeypatch.setenv(TEST_KEY_VARIABLE, TEST_KEY)
    return TEST_KEY


@pytest.fixture
def make_backend(chat_server: ChatServer, api_key: str) -> Callable[..., Any]:
    """Build a litellm backend aimed at the test server, with short timeouts and backoff.

    Keyword arguments override the defaults; one given as None is left out of the recipe.
    """
    from selros_core.registry import Registry

    registry = Registry()

    def build(**params: Any) -> Any:
        settings = {"model": "openai/test-model", "api_base": chat_server.api_base, "api_key_env": TEST_KEY_VARIABLE,
                    "timeout_s": 2.0, "retries": 2, "backoff_s": 0.01, **params}
        return registry.create("backend", "litellm", {k: v for k, v in settings.items() if v is not None})

    return build
