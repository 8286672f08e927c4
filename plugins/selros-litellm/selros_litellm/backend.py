"""The ``litellm`` LLM backend: one chat-completion request per prompt, through litellm.

litellm is imported when the backend is built, never when this distribution is
registered. Before that import the backend makes litellm use its bundled model
cost map and stay offline for everything it would fetch on its own (the cost map,
tokenizers); the requests to the configured provider are the only traffic.
API keys come only from the environment and are never put into a completion,
an error message or a log line.
"""

from __future__ import annotations

import os
import re
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from types import ModuleType
from typing import Any, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from selros_core.errors import SelrosError
from selros_core.interfaces import Completion, CompletionRequest, LLMBackend

from .pacing import RequestPacer, backoff_delay, parse_retry_after

ENVIRONMENT_VARIABLE_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")

MANAGED_ARGUMENTS = {
    "model": "model or model_env",
    "messages": "the labeler's prompt",
    "api_base": "api_base",
    "base_url": "api_base",
    "api_key": "api_key_env",
    "timeout": "timeout_s",
    "request_timeout": "timeout_s",
    "temperature": "temperature",
    "max_tokens": "max_tokens",
    "response_format": "structured_output",
    "num_retries": "retries",
    "max_retries": "retries",
    "stream": "nothing (streaming is not used)",
}
"""litellm arguments the backend sets itself, with the parameter that controls each."""

SECRET_NAME = re.compile(r"key|secret|password|credential|authorization|token(?!s)")
"""Parts of an option or header name that mark it as a secret (``..._tokens`` counts are not)."""

RETRYABLE_STATUS = {408, 409, 425, 429}
"""HTTP statuses below 500 that are worth another attempt."""


class LiteLLMParams(BaseModel):
    """Recipe options of the ``litellm`` backend."""

    model_config = ConfigDict(extra="forbid", protected_namespaces=())

    model: str = Field("", description="litellm model name '<provider>/<model>', e.g. openai/gpt-4o-mini, "
                                        "anthropic/claude-sonnet-4-5, ollama_chat/llama3.1, hosted_vllm/Qwen/Qwen2.5-7B-Instruct; "
                                        "give this or model_env")
    model_env: str = Field("", description="name of an environment variable holding the model name (instead of model)")
    api_base: str | None = Field(None, description="server URL, e.g. http://localhost:8000/v1 for an OpenAI-compatible "
                                                   "server; None uses the provider's default")
    api_key_env: str | None = Field(None, description="name of the environment variable holding the API key; "
                                                      "None lets litellm read the provider's usual variable "
                                                      "(OPENAI_API_KEY, ANTHROPIC_API_KEY, ...)")
    temperature: float | None = Field(0.0, ge=0.0, le=2.0, description="sampling temperature; None sends none "
                                                                       "(for models that accept only their default)")
    max_tokens: int | None = Field(2048, gt=0, description="upper bound of answer tokens; None uses the provider's default")
    timeout_s: float = Field(60.0, gt=0.0, description="seconds to wait for one answer before the attempt fails")
    retries: int = Field(3, ge=0, le=20, description="further attempts after a timeout, a connection error, a malformed "
                                                    "answer or HTTP 408/409/425/429/5xx")
    backoff_s: float = Field(1.0, ge=0.0, description="wait after the first failed attempt; doubled after each further one")
    max_backoff_s: float = Field(60.0, ge=0.0, description="longest wait between attempts, a server's Retry-After included")
    concurrency: int = Field(4, ge=1, le=64, description="most requests in flight at once (complete_many runs them in threads)")
    requests_per_minute: float | None = Field(None, gt=0.0, description="most request starts per minute, evenly spaced; "
                                                                        "None for no limit")
    structured_output: Literal["auto", "on", "off"] = Field(
        "auto", description="send the answer's JSON schema as response_format: auto = when litellm knows the model "
                            "supports it, on = always (e.g. vLLM, Ollama, recent OpenAI-compatible servers), off = never")
    strict_schema: bool = Field(False, description="ask the provider to enforce the schema exactly (OpenAI strict mode: "
                                                   "the schema must then require every property and forbid others)")
    provider_options: dict[str, Any] = Field(default_factory=dict, description="further litellm.completion arguments, "
                                                                               "e.g. {top_p: 0.9, seed: 7, drop_params: true}; "
                                                                               "never keys or tokens")

    @field_validator("model_env", "api_key_env")
    @classmethod
    def _is_variable_name(cls, value: str | None) -> str | None:
        if value and not ENVIRONMENT_VARIABLE_NAME.match(value):
            raise ValueError("must be the NAME of an environment variable (letters, digits and underscores, "
                             "e.g. OPENAI_API_KEY), not its value")
        return value

    @field_validator("provider_options")
    @classmethod
    def _no_managed_or_secret_options(cls, options: dict[str, Any]) -> dict[str, Any]:
        for name in options:
            if name in MANAGED_ARGUMENTS:
                raise ValueError(f"{name!r} is set by the backend; use {MANAGED_ARGUMENTS[name]} instead")
            if looks_secret(name):
                raise ValueError(f"{name!r} looks like a secret; secrets come only from the environment "
                                 "(use api_key_env)")
        headers = options.get("extra_headers") or {}
        if not isinstance(headers, dict):
            raise ValueError("extra_headers must be a mapping of header names to values")
        for header in headers:
            if looks_secret(str(header)):
                raise ValueError(f"header {header!r} looks like a secret; secrets come only from the environment "
                                 "(use api_key_env)")
        return options

    @model_validator(mode="after")
    def _one_model_source(self) -> "LiteLLMParams":
        if bool(self.model) == bool(self.model_env):
            raise ValueError("give exactly one of model (a litellm model name such as openai/gpt-4o-mini) "
                             "and model_env (the name of an environment variable holding it)")
        return self


def looks_secret(name: str) -> bool:
    """True when an option or header name suggests it carries a key, token or password."""
    return SECRET_NAME.search(name.lower()) is not None


def mask_secrets(text: str, also: str | None = None) -> str:
    """``text`` with the value of every secret-looking environment variable (and of ``also``) as ``***``."""
    for name, value in os.environ.items():
        if len(value) >= 8 and (name == also or SECRET_NAME.search(name.lower())):
            text = text.replace(value, "***")
    return text


def load_litellm() -> ModuleType:
    """Import litellm offline: bundled cost map, nothing fetched on its own, no banner on errors.

    An environment that sets ``LITELLM_LOCAL_MODEL_COST_MAP`` or ``LITELLM_OFFLINE_MODE``
    itself keeps its values.
    """
    os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")
    os.environ.setdefault("LITELLM_OFFLINE_MODE", "true")
    import litellm

    litellm.suppress_debug_info = True
    return litellm


class MalformedAnswer(Exception):
    """A response that arrived but is not a usable chat completion."""


@dataclass(frozen=True)
class Failure:
    """What went wrong in one attempt, as the error message will tell it."""

    summary: str
    hint: str
    retryable: bool
    retry_after_s: float | None = None


class LiteLLMBackend(LLMBackend):
    """Chat completions from any provider litellm speaks, with retries, pacing and cost accounting."""

    Params = LiteLLMParams
    supports_schema: ClassVar[bool] = True

    def __init__(self, params: LiteLLMParams | None = None) -> None:
        super().__init__(params)
        settings: LiteLLMParams = self.params
        self.model = settings.model or self._model_from_environment(settings.model_env)
        if settings.api_key_env is not None and not os.environ.get(settings.api_key_env):
            raise SelrosError(f"backend litellm: the environment variable {settings.api_key_env} (api_key_env) is not "
                              f"set; export the API key for model {self.model!r} in it")
        self._litellm = load_litellm()
        missing = self._missing_key_variables()
        if missing:  # litellm would refuse every request; say so once, before any work
            raise SelrosError(f"backend litellm: no API key for model {self.model!r}; export "
                              f"{' or '.join(missing)}, or name the variable holding the key in api_key_env (a "
                              "keyless OpenAI-compatible server works as hosted_vllm/<model> with api_base)")
        self.supports_schema = self._schema_enabled(settings.structured_output)
        self._in_flight = threading.BoundedSemaphore(settings.concurrency)
        self._pacer = RequestPacer(settings.requests_per_minute)

    @staticmethod
    def _model_from_environment(variable: str) -> str:
        model = os.environ.get(variable, "").strip()
        if not model:
            raise SelrosError(f"backend litellm: the environment variable {variable} (model_env) is not set; set it "
                              "to a litellm model name such as openai/gpt-4o-mini or ollama_chat/llama3.1")
        return model

    def _schema_enabled(self, mode: str) -> bool:
        if mode != "auto":
            return mode == "on"
        try:
            return bool(self._litellm.supports_response_schema(model=self.model))
        except Exception:  # litellm raises for models it has never heard of: they get no schema
            return False

    @property
    def endpoint(self) -> str:
        """Where requests go, for messages."""
        return self.params.api_base or "the provider's default endpoint"

    def complete(self, request: CompletionRequest) -> Completion:
        """Send one request, retrying transient failures; raise SelrosError when all attempts fail."""
        arguments = self._arguments(request)
        failures = 0
        while True:
            self._pacer.wait()
            started = time.monotonic()
            try:
                with self._in_flight:
                    response = self._litellm.completion(**arguments, **self._credentials())
                return self._completion_from(response, time.monotonic() - started)
            except SelrosError:
                raise
            except Exception as error:
                failure = self._classify(error)
            failures += 1
            if not failure.retryable or failures > self.params.retries:
                raise SelrosError(self._failure_message(failure, failures)) from None
            wait = backoff_delay(failures, self.params.backoff_s, self.params.max_backoff_s)
            if failure.retry_after_s is not None:
                wait = min(failure.retry_after_s, self.params.max_backoff_s)
            time.sleep(wait)

    def complete_many(self, requests: list[CompletionRequest]) -> list[Completion | Exception]:
        """Answer requests concurrently (at most ``concurrency`` at once), in the order given."""
        workers = min(self.params.concurrency, max(1, len(requests)))
        with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="selros-litellm") as pool:
            futures = [pool.submit(self.complete, request) for request in requests]
        results: list[Completion | Exception] = []
        for future in futures:
            error = future.exception()
            results.append(future.result() if error is None else error)
        return results

    def _arguments(self, request: CompletionRequest) -> dict[str, Any]:
        settings: LiteLLMParams = self.params
        arguments: dict[str, Any] = {
            "model": self.model,
            "messages": [message.model_dump() for message in request.messages],
            "timeout": settings.timeout_s,
            "num_retries": 0,  # the backend retries itself, with backoff and Retry-After
            "max_retries": 0,
        }
        if settings.api_base:
            arguments["api_base"] = settings.api_base
        if settings.temperature is not None:
            arguments["temperature"] = settings.temperature
        if settings.max_tokens is not None:
            arguments["max_tokens"] = settings.max_tokens
        if self.supports_schema and request.response_schema is not None:
            arguments["response_format"] = {
                "type": "json_schema",
                "json_schema": {"name": request.schema_name, "schema": request.response_schema,
                                "strict": settings.strict_schema},
            }
        arguments.update(settings.provider_options)
        return arguments

    def _credentials(self) -> dict[str, str]:
        variable = self.params.api_key_env
        if variable is None:
            return {}
        key = os.environ.get(variable)
        if not key:
            raise SelrosError(f"backend litellm: the environment variable {variable} (api_key_env) is no longer set; "
                              f"export the API key for model {self.model!r} in it")
        return {"api_key": key}

    def _completion_from(self, response: Any, latency_s: float) -> Completion:
        choices = getattr(response, "choices", None) or []
        if not choices:
            raise MalformedAnswer("the answer has no choices")
        text = getattr(getattr(choices[0], "message", None), "content", None)
        if not isinstance(text, str) or not text.strip():
            raise MalformedAnswer("the answer's first choice has no text")
        usage = getattr(response, "usage", None)
        return Completion(
            text=text,
            model=getattr(response, "model", None) or self.model,
            prompt_tokens=int(getattr(usage, "prompt_tokens", 0) or 0),
            completion_tokens=int(getattr(usage, "completion_tokens", 0) or 0),
            cost_usd=self._cost_of(response),
            latency_s=round(latency_s, 4),
        )

    def _cost_of(self, response: Any) -> float:
        try:
            return float(self._litellm.completion_cost(completion_response=response) or 0.0)
        except Exception:  # models without a known price (local servers, new names) cost 0 in the accounting
            return 0.0

    def _classify(self, error: Exception) -> Failure:
        """Turn one attempt's exception into a Failure (litellm maps every provider's errors to its own types)."""
        litellm = self._litellm
        detail = self._clean(str(error))
        if isinstance(error, MalformedAnswer):
            return Failure(f"a malformed answer ({detail})", self._malformed_hint(), retryable=True)
        if isinstance(error, litellm.Timeout):
            return Failure(f"no answer within timeout_s = {self.params.timeout_s:g} s",
                           "check that the server is up, or raise timeout_s or retries", retryable=True)
        status = getattr(error, "status_code", None)
        response = getattr(error, "response", None)
        headers = getattr(response, "headers", None)
        if isinstance(status, int) and headers:  # a status the server really sent (litellm invents 500 otherwise)
            return Failure(f"HTTP {status} ({detail})", self._status_hint(status),
                           retryable=status in RETRYABLE_STATUS or status >= 500,
                           retry_after_s=parse_retry_after(headers.get("retry-after")))
        missing = self._missing_key_variables()
        if missing:  # litellm refused to send the request without a key
            return Failure(f"no API key ({detail})",
                           f"litellm found no key for this model; export {' or '.join(missing)}, or name the "
                           "variable holding the key in api_key_env (a keyless OpenAI-compatible server works "
                           "as hosted_vllm/<model>)", retryable=False)
        if isinstance(error, litellm.APIConnectionError) or (isinstance(status, int) and status >= 500):
            return Failure(f"no valid answer ({detail})", self._malformed_hint(), retryable=True)
        return Failure(f"{type(error).__name__} ({detail})",
                       "check model, api_base and provider_options", retryable=False)

    def _missing_key_variables(self) -> list[str]:
        """The provider's key variables litellm looks for and does not find (none when api_key_env is given)."""
        if self.params.api_key_env is not None:
            return []
        try:
            report = self._litellm.validate_environment(model=self.model, api_base=self.params.api_base)
        except Exception:  # an unknown provider: nothing to say about its keys
            return []
        return [name for name in report.get("missing_keys", []) if name.endswith("_API_KEY")]

    def _malformed_hint(self) -> str:
        return ("check that api_base points at a running server that speaks the API of the model's provider "
                "prefix (for openai/ and hosted_vllm/ an OpenAI-compatible one, usually ending in /v1)")

    def _status_hint(self, status: int) -> str:
        if status in (401, 403):
            variable = self.params.api_key_env or "the provider's usual key variable"
            return f"the server refused the credentials; check the API key in {variable}"
        if status == 404:
            return "check model (litellm names it '<provider>/<model>') and api_base"
        if status == 429:
            return "the provider's rate limit; lower concurrency or requests_per_minute, or raise retries"
        if status >= 500:
            return "the server failed; try again later or raise retries"
        return "the provider rejected the request; check temperature, max_tokens, structured_output and provider_options"

    def _failure_message(self, failure: Failure, attempts: int) -> str:
        tries = f"{attempts} attempt{'s' if attempts > 1 else ''}"
        if not failure.retryable:
            tries += " (not retried: the failure is not transient)"
        return (f"backend litellm: the request to model {self.model!r} at {self.endpoint} failed after {tries}: "
                f"{failure.summary}; {failure.hint}")

    def _clean(self, text: str) -> str:
        """litellm's message without its class-name prefixes, shortened, with every key masked."""
        text = re.sub(r"^(litellm\.\w+:\s*)?(\w+:\s*)?(\w+Exception - )?", "", text.strip())
        text = mask_secrets(" ".join(text.split()), also=self.params.api_key_env)
        return text if len(text) <= 300 else text[:297] + "..."
