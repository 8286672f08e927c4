"""The AI2-THOR plugins register through their entry point without importing ai2thor."""

import json
import subprocess
import sys

CODE = """
import json, sys
from selros_core.registry import Registry
registry = Registry()
specs = {f"{kind}:{name}": spec.distribution for (kind, name), spec in registry.specs().items()}
environment = registry.create("environment", "ai2thor", {"scene_name": "FloorPlan1"})
print(json.dumps({"specs": specs, "ai2thor_imported": "ai2thor" in sys.modules}))
"""


def test_plugins_register_and_validating_a_recipe_does_not_import_ai2thor():
    completed = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    report = json.loads(completed.stdout.strip().splitlines()[-1])
    assert report["specs"]["environment:ai2thor"] == "selros-ai2thor"
    assert report["specs"]["detector:ai2thor-metadata"] == "selros-ai2thor"
    assert report["ai2thor_imported"] is False
