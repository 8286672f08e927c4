"""docs/plugins.md is true: its code blocks, installed through a real entry point, run as the guide says.

The blocks become the package ``my_selros`` with a ``.dist-info`` folder made from the guide's
``pyproject.toml`` block (what pip would leave), the guide's recipe runs against a chat server
on 127.0.0.1 that answers like a model would, and the guide's test runs under pytest.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import textwrap
import threading
import tomllib
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
GUIDE = REPO / "docs" / "plugins.md"
TEMPLATE = REPO / "examples" / "plugin-template"
BLOCK = re.compile(r"^( *)```(python|toml|yaml)\n(.*?)^\1```", re.MULTILINE | re.DOTALL)
EXAMPLES = ("components", "nearby", "one_question", "chat_http")


def guide_blocks() -> dict[str, str]:
    """The guide's code blocks by the file named on their first line (``# my_selros/nearby.py``), or by language."""
    blocks: dict[str, str] = {}
    for indent, language, code in BLOCK.findall(GUIDE.read_text(encoding="utf-8")):
        code = textwrap.dedent(code)
        first = code.splitlines()[0]
        key = first[2:].strip() if first.startswith("# ") and "." in first.split()[-1] else language
        blocks.setdefault(key, code)
    return blocks


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The guide's package and its distribution metadata, as installed."""
    site = tmp_path_factory.mktemp("site")
    blocks = guide_blocks()
    package = site / "my_selros"
    package.mkdir()
    (package / "__init__.py").write_text("")
    for key, code in blocks.items():
        if key.startswith("my_selros/"):
            (site / key).write_text(code)
    project = tomllib.loads(blocks["toml"])["project"]
    info = site / f"{project['name'].replace('-', '_')}-{project['version']}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {project['name']}\nVersion: {project['version']}\n"
                                   + "".join(f"Requires-Dist: {d}\n" for d in project["dependencies"]))
    entry_points = "".join(f"{name} = {target}\n" for name, target in project["entry-points"]["selros"].items())
    (info / "entry_points.txt").write_text(f"[selros]\n{entry_points}")
    return site


def selros(site: Path, *argv: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(site)}
    return subprocess.run([sys.executable, "-m", "selros_core.cli", *argv], capture_output=True, text=True,
                          env=env, cwd=cwd, timeout=180)


def room_type(line: str) -> str:
    """What the test server thinks a segment is, from the objects its prompt line names."""
    for keyword, kind in (("Toilet", "Bathroom"), ("Bed", "Bedroom"), ("Fridge", "Kitchen"),
                          ("StoveBurner", "Kitchen")):
        if keyword in line:
            return kind
    return "LivingRoom"


class ChatServer(ThreadingHTTPServer):
    """An OpenAI-compatible chat server that answers in the line formats of docs/plugins.md."""

    def __init__(self, failing: bool = False) -> None:
        super().__init__(("127.0.0.1", 0), ChatHandler)
        self.failing = failing
        self.requests: list[dict] = []
        self.answers: list[str] = []
        threading.Thread(target=self.serve_forever, daemon=True).start()

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.server_address[1]}/v1"

    def answer(self, prompt: str) -> str:
        asked = re.search(r'of the form "Room (\d+): <type>"', prompt)
        if asked:  # a room-level question of the hierarchical labeler
            facts = next(line for line in prompt.splitlines() if line.startswith(f"Room {asked.group(1)}:"))
            return f"Room {asked.group(1)}: {room_type(facts)}. The objects say so."
        segments = dict(re.findall(r"^Room (\d{3}):(.*)$", prompt, re.MULTILINE)[::-1])
        return "\n".join(f"Room {seg}: {room_type(line)}{int(seg)}" for seg, line in sorted(segments.items()))


class ChatHandler(BaseHTTPRequestHandler):
    def do_POST(self) -> None:
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        server: ChatServer = self.server  # type: ignore[assignment]
        server.requests.append({"path": self.path, **body})
        if server.failing:
            self.send_error(500, "the model is down")
            return
        text = server.answer(body["messages"][-1]["content"])
        server.answers.append(text)
        reply = json.dumps({"model": body["model"], "choices": [{"message": {"role": "assistant", "content": text}}],
                            "usage": {"prompt_tokens": 10, "completion_tokens": 5}}).encode()
        self.send_response(200)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(reply)))
        self.end_headers()
        self.wfile.write(reply)

    def log_message(self, *args) -> None:
        pass


@pytest.fixture
def chat_server():
    servers: list[ChatServer] = []

    def start(failing: bool = False) -> ChatServer:
        servers.append(ChatServer(failing))
        return servers[-1]

    yield start
    for server in servers:
        server.shutdown()
        server.server_close()


def test_every_kind_has_a_complete_example_of_20_to_30_lines():
    blocks = guide_blocks()
    for name in EXAMPLES:
        code = blocks[f"my_selros/{name}.py"]
        lines = code.splitlines()[1:]  # after the file name
        assert 20 <= len(lines) <= 30, (name, len(lines))
        compile(code, name, "exec")


def test_the_segmenter_example_is_the_template_segmenter_and_dependencies_agree():
    blocks = guide_blocks()
    template_code = (TEMPLATE / "selros_plugin_template" / "components.py").read_text()
    assert blocks["my_selros/components.py"].split("\n", 1)[1] == template_code
    guide_project = tomllib.loads(blocks["toml"])["project"]
    template_project = tomllib.loads((TEMPLATE / "pyproject.toml").read_text())["project"]
    core_range = next(d for d in guide_project["dependencies"] if d.startswith("selros-core"))
    assert core_range in template_project["dependencies"]
    for pyproject in (REPO / "plugins").glob("*/pyproject.toml"):
        assert f'"{core_range}"' in pyproject.read_text(), pyproject
    from selros_core import PLUGIN_API_VERSION, __version__

    low, high = re.fullmatch(r"selros-core>=([\d.]+),<([\d.]+)", core_range).groups()
    version = tuple(int(part) for part in __version__.split("."))
    assert tuple(map(int, low.split("."))) <= version < tuple(map(int, high.split(".")))
    assert f"SELROS_PLUGIN_API = {PLUGIN_API_VERSION}" in blocks["my_selros/plugin.py"]


def test_the_guide_plugins_are_listed_from_their_distribution(site, tmp_path):
    listed = selros(site, "plugins", "--json", cwd=tmp_path)
    assert listed.returncode == 0, listed.stderr
    report = json.loads(listed.stdout)
    ours = {(kind, entry["name"]) for kind, entries in report["plugins"].items() for entry in entries
            if entry["distribution"] == "my-selros"}
    assert ours == {("segmenter", "my-doorway-components"), ("detector", "nearby"), ("labeler", "one-question"),
                    ("backend", "chat-http")}
    assert report["broken"] == []
    params = selros(site, "plugins", "--params", "chat-http", cwd=tmp_path)
    assert "  model: str, required" in params.stdout and "the server's URL, up to /v1" in params.stdout


def test_the_guide_test_passes(site, tmp_path):
    (tmp_path / "test_my_selros.py").write_text(guide_blocks()["test_my_selros.py"])
    completed = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(tmp_path)],
                               capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(site)},
                               cwd=tmp_path, timeout=180)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    assert "1 passed" in completed.stdout


def recipe_file(tmp_path: Path) -> Path:
    recipe = tmp_path / "recipe.yaml"
    recipe.write_text(guide_blocks()["recipe.yaml"])
    assert yaml.safe_load(recipe.read_text())["backend"]["name"] == "chat-http"
    return recipe


def test_the_guide_recipe_runs_with_all_four_plugins(site, tmp_path, chat_server):
    server = chat_server()
    run = selros(site, "run", str(recipe_file(tmp_path)), "--out", "out", "--set", f"backend.params.base_url={server.url}",
                 cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    [request] = server.requests
    assert request["path"] == "/v1/chat/completions" and request["model"] == "my-model"
    assert [m["role"] for m in request["messages"]] == ["system", "user"]
    assert "objects: " in request["messages"][1]["content"]  # the nearby detector saw something
    answered = dict(re.findall(r"^Room (\d+): (\w+)$", server.answers[0], re.MULTILINE))
    document = json.loads((tmp_path / "out" / "semantic.json").read_text())
    assert {f"{s['id']:03d}": s["label"] for s in document["segments"]} == answered
    assert document["llm_usage"]["prompt_tokens"] == 10 and document["warnings"] == []


def test_the_backend_example_serves_the_hierarchical_labeler(site, tmp_path, chat_server):
    server = chat_server()
    run = selros(site, "run", str(recipe_file(tmp_path)), "--out", "out", "--set", f"backend.params.base_url={server.url}",
                 "--set", "labeler.name=hierarchical", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    document = json.loads((tmp_path / "out" / "semantic.json").read_text())
    segments = len(document["segments"])
    assert len(server.requests) == segments + 1  # one room-level question per segment, one environment-level
    final = dict(re.findall(r"^Room (\d+): (\w+)$", server.answers[-1], re.MULTILINE))
    assert {f"{s['id']:03d}": s["label"] for s in document["segments"]} == final
    assert all(s["first_guess"] == re.sub(r"\d+$", "", s["label"]) for s in document["segments"])
    assert not [w for w in document["warnings"] if "failed" in w]


def test_a_backend_that_fails_every_request_fails_the_run(site, tmp_path, chat_server):
    server = chat_server(failing=True)
    run = selros(site, "run", str(recipe_file(tmp_path)), "--out", "out", "--set", f"backend.params.base_url={server.url}",
                 cwd=tmp_path)
    assert run.returncode == 2
    assert "backend 'chat-http' failed every one of its 1 requests" in run.stderr
    assert "HTTP Error 500" in run.stderr and not (tmp_path / "out").exists()
