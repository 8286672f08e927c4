"""Draw the README's figure: map, VRF segments S, and named merged rooms S' of the quickstart home.

    .venv/bin/python scripts/readme_figure.py   # writes docs/images/quickstart_overview.png
"""

from pathlib import Path

import cv2
import numpy as np

from selros_core.mapio import colorize
from selros_core.inputs import load_scene
from selros_core.overview import draw_overview
from selros_core.pipeline import Pipeline
from selros_core.recipe import load_recipe

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    recipe = load_recipe(ROOT / "examples" / "quickstart.yaml")
    result = Pipeline.from_recipe(recipe).run(load_scene(recipe.input))
    overview = draw_overview(result)
    height, width = overview.shape[:2]
    occupancy = result.scene.map
    grey = np.where(occupancy.free, 255, 0).astype(np.uint8)
    panels = [cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR), colorize(result.segmentation.labels, occupancy)]
    panels = [cv2.resize(p, (width, height), interpolation=cv2.INTER_NEAREST) for p in panels] + [overview]
    titles = ["map (furniture = black)", f"VRF segments S ({len(result.segmentation.rooms)})",
              f"named rooms S' ({len(result.improved.rooms)})"]
    framed = []
    for panel, title in zip(panels, titles):
        header = np.full((36, width, 3), 255, np.uint8)
        cv2.putText(header, title, (8, 25), cv2.FONT_HERSHEY_SIMPLEX, 0.7, (0, 0, 0), 1, cv2.LINE_AA)
        framed.append(np.vstack([header, panel]))
    gap = np.full((height + 36, 12, 3), 255, np.uint8)
    figure = np.hstack([framed[0], gap, framed[1], gap, framed[2]])
    scale = 1500 / figure.shape[1]
    figure = cv2.resize(figure, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    out = ROOT / "docs" / "images" / "quickstart_overview.png"
    cv2.imwrite(str(out), figure)
    print(out)


if __name__ == "__main__":
    main()
