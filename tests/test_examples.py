"""Every example recipe names installed plugins with valid parameters, and the embedding example runs."""

import subprocess
import sys
from pathlib import Path

import pytest

from selros_core.recipe import load_recipe
from selros_core.registry import default_registry

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
STAGE_KINDS = {"segmenter": "segmenter", "detector": "detector", "interpreter": "interpreter",
               "labeler": "labeler", "backend": "backend", "merger": "merger"}


@pytest.mark.parametrize("recipe_path", sorted(EXAMPLES.glob("*.yaml")), ids=lambda p: p.name)
def test_example_recipe_is_valid(recipe_path):
    recipe = load_recipe(recipe_path)
    registry = default_registry()
    stages = [(kind, getattr(recipe, stage)) for stage, kind in STAGE_KINDS.items()]
    if recipe.input is not None and recipe.input.environment is not None:
        stages.append(("environment", recipe.input.environment))
    for kind, config in stages:
        if config is None:
            continue
        cls = registry.load_class(kind, config.name)
        cls.Params.model_validate(config.params)


def test_embedding_example_names_rooms():
    completed = subprocess.run([sys.executable, str(EXAMPLES / "embed_robot_node.py")], capture_output=True,
                               text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    rooms = [line for line in completed.stdout.splitlines() if line.startswith("{")]
    assert len(rooms) == 2
    assert "'label': 'Kitchen1'" in rooms[0] and "'label': 'Bedroom1'" in rooms[1]
