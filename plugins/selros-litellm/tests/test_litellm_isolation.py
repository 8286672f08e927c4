"""litellm stays out of plugin listing, and talks to nothing but the configured server.

The network checks run Python in a subprocess whose HTTP(S)_PROXY points at a trap on
127.0.0.1 that records every tunnel or request it is asked for and refuses it, with
NO_PROXY letting traffic to 127.0.0.1 through. Python's HTTP clients and litellm's
native fetcher both honour these variables, so any download litellm attempts on its own
shows up in the trap.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import threading
from collections.abc import Iterator

import pytest

BACKEND_CALL = """
import json, sys
from selros_core import CompletionRequest, Message
from selros_core.registry import Registry
backend = Registry().create("backend", "litellm", json.loads(sys.argv[1]))
completion = backend.complete(CompletionRequest(messages=[Message(role="user", content="offline?")]))
print(completion.model_dump_json(), flush=True)
# The control: litellm's own download, re-enabled and aimed at the second trap, must be caught.
import os, litellm
os.environ.update(LITELLM_OFFLINE_MODE="false", LITELLM_LOCAL_MODEL_COST_MAP="false")
for name in ("HTTP_PROXY", "HTTPS_PROXY", "ALL_PROXY", "http_proxy", "https_proxy", "all_proxy"):
    os.environ[name] = sys.argv[2]
litellm.get_model_cost_map(url=litellm.model_cost_map_url)
"""


class ProxyTrap:
    """A TCP listener that records the first line of every request it gets, then hangs up."""

    def __init__(self) -> None:
        self.first_lines: list[str] = []
        self._socket = socket.create_server(("127.0.0.1", 0))
        self._socket.settimeout(0.1)
        self._stopped = threading.Event()
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self._socket.getsockname()[1]}"

    def _serve(self) -> None:
        while not self._stopped.is_set():
            try:
                connection, _ = self._socket.accept()
            except TimeoutError:
                continue
            with connection:
                connection.settimeout(2.0)
                try:
                    self.first_lines.append(connection.recv(4096).split(b"\r\n")[0].decode("latin-1"))
                except OSError as error:
                    self.first_lines.append(f"<{type(error).__name__}>")

    def stop(self) -> None:
        self._stopped.set()
        self._thread.join()
        self._socket.close()

    def environment(self) -> dict[str, str]:
        """This process's environment without litellm settings, every proxy variable aimed at the trap."""
        env = {name: value for name, value in os.environ.items() if not name.startswith("LITELLM_")}
        for name in ("HTTP_PROXY", "HTTPS_PROXY", "ALL_PROXY", "http_proxy", "https_proxy", "all_proxy"):
            env[name] = self.url
        env["NO_PROXY"] = env["no_proxy"] = "127.0.0.1,localhost"
        return env


@pytest.fixture
def proxy_traps() -> Iterator[tuple[ProxyTrap, ProxyTrap]]:
    traps = ProxyTrap(), ProxyTrap()
    yield traps
    for trap in traps:
        trap.stop()


def test_listing_plugins_does_not_import_litellm():
    probe = ("import sys\nfrom selros_core.cli import main\ncode = main(['plugins'])\n"
             "print('litellm imported:', 'litellm' in sys.modules, 'exit:', code)")
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=60)

    lines = result.stdout.splitlines()
    assert any(line.split()[:2] == ["litellm", "selros-litellm"] for line in lines), result.stdout
    assert lines[-1] == "litellm imported: False exit: 0"


def test_the_backend_reaches_only_the_configured_server(proxy_traps, chat_server, api_key):
    """The backend call downloads nothing; litellm's own download, re-enabled afterwards, is caught (the control)."""
    backend_trap, control_trap = proxy_traps
    params = {"model": "openai/gpt-4o-mini", "api_base": chat_server.api_base,
              "api_key_env": "SELROS_TEST_LLM_KEY", "timeout_s": 5.0, "retries": 0}
    result = subprocess.run([sys.executable, "-c", BACKEND_CALL, json.dumps(params), control_trap.url],
                            env=backend_trap.environment(), capture_output=True, text=True, timeout=120)

    assert result.stdout, result.stderr
    completion = json.loads(result.stdout.splitlines()[0])
    assert completion["text"] == "echo: offline?"
    assert completion["cost_usd"] > 0.0  # priced from the bundled cost map, not a downloaded one
    assert len(chat_server.requests) == 1
    assert backend_trap.first_lines == []
    assert any(line.startswith("CONNECT ") for line in control_trap.first_lines), (
        "litellm's cost-map download did not reach the trap; the check needs another control")
