"""Every distribution's pyproject.toml has the metadata a wheel needs (issue 14: builds without deprecations)."""

import re
import tomllib
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PYPROJECTS = [REPO / "pyproject.toml", *sorted((REPO / "plugins").glob("*/pyproject.toml"))]


@pytest.mark.parametrize("path", PYPROJECTS, ids=lambda p: p.parent.name)
def test_metadata_is_complete_and_current(path):
    data = tomllib.loads(path.read_text())
    project, folder = data["project"], path.parent
    assert any(re.fullmatch(r"setuptools>=(\d+)", r) and int(r.split(">=")[1]) >= 77
               for r in data["build-system"]["requires"]), "SPDX license strings need setuptools>=77"
    assert project["license"] == "MIT"  # an SPDX expression, not the deprecated table
    assert all((folder / name).is_file() for name in project["license-files"])
    assert (folder / project["readme"]).is_file()
    assert project["urls"] and project["keywords"] and project["authors"] and project["description"]
    assert "Programming Language :: Python :: 3 :: Only" in project["classifiers"]
    assert not [c for c in project["classifiers"] if c.startswith("License ::")]  # refused beside an SPDX license
    ours = [d for extra in [project["dependencies"], *project.get("optional-dependencies", {}).values()]
            for d in extra if d.startswith("selros-")]
    assert all(re.fullmatch(r"selros-[a-z]+>=0\.1,<0\.2", d) for d in ours), ours
    if path.parent != REPO:
        assert "selros-core>=0.1,<0.2" in project["dependencies"]
