"""The detectors register through their entry point, and listing plugins imports neither torch nor transformers."""

import json
import subprocess
import sys

LISTING = """
import contextlib, io, json, sys
from selros_core.cli import main
out = io.StringIO()
with contextlib.redirect_stdout(out):
    status = main(["plugins", "--json"])
listing = json.loads(out.getvalue())
heavy = sorted(name for name in ("torch", "transformers", "huggingface_hub", "ai2thor") if name in sys.modules)
print(json.dumps({"status": status, "listing": listing, "heavy": heavy}))
"""


def test_selros_plugins_lists_owlvit_without_importing_torch():
    completed = subprocess.run([sys.executable, "-c", LISTING], capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    report = json.loads(completed.stdout.strip().splitlines()[-1])
    assert report["status"] == 0
    detectors = {entry["name"]: entry for entry in report["listing"]["plugins"]["detector"]}
    assert detectors["owlvit"]["distribution"] == "selros-detectors"
    assert detectors["owlvit"]["target"] == "selros_detectors.owlvit:OwlVitDetector"
    assert "detic" not in detectors
    assert report["heavy"] == []


def test_building_the_detector_from_a_recipe_still_does_not_import_torch():
    code = ("import json, sys\nfrom selros_core.registry import Registry\n"
            "detector = Registry().create('detector', 'owlvit', {'device': 'cpu'})\n"
            "print(json.dumps({'queries': len(detector.queries), 'torch': 'torch' in sys.modules}))")
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    report = json.loads(completed.stdout.strip().splitlines()[-1])
    assert report["torch"] is False
    assert report["queries"] > 100
