"""Registers the dataset readers (imports nothing heavy)."""

from selros_core.hookspecs import hookimpl
from selros_core.registry import PluginSpec


@hookimpl
def selros_plugins() -> list[PluginSpec]:
    return [
        PluginSpec("dataset", "selros-release", "selros_datasets.release:SelrosReleaseReader",
                   "the SeLRoS authors' release layout (VRF colour segmentations, object lists, colour ground truth)"),
        PluginSpec("dataset", "map-folder", "selros_datasets.mapfolder:MapFolderReader",
                   "a folder of NAME.png + NAME_gt_segmentation.png pairs (Bormann et al.'s floor plans)"),
        PluginSpec("dataset", "generated", "selros_datasets.generated:GeneratedHomes",
                   "generated:COUNT furnished homes of the embedded home simulator, seeded"),
        PluginSpec("dataset", "procthor", "selros_datasets.procthor:ProcthorHouses",
                   "ProcTHOR houses from a .json / .jsonl / .jsonl.gz file or a folder of them"),
        PluginSpec("dataset", "release-like", "selros_datasets.release_like:ReleaseLikeHomes",
                   "release-like:COUNT generated homes as the SeLRoS release gives them (reachable maps, vrf S, "
                   "Detic-like lists), seeded"),
    ]
