import subprocess
import sys
import types

import pytest

from selros_core import SelrosError
from selros_core.hookspecs import hookimpl
from selros_core.registry import PluginSpec, Registry

from core_fixtures import ComponentSegmenter


def test_in_test_plugin_is_discovered_and_built_with_params():
    registry = Registry(load_entry_points=False)
    registry.add("segmenter", "components", ComponentSegmenter)
    assert registry.names("segmenter") == ["components"]
    segmenter = registry.create("segmenter", "components", {"erosion_px": 3})
    assert isinstance(segmenter, ComponentSegmenter)
    assert segmenter.params.erosion_px == 3


def test_unknown_name_lists_known_plugins():
    registry = Registry(load_entry_points=False)
    registry.add("segmenter", "components", ComponentSegmenter)
    with pytest.raises(SelrosError, match="unknown segmenter plugin 'vfr'; known segmenter plugins: components"):
        registry.create("segmenter", "vfr")


def test_bad_params_name_the_field_and_valid_keys():
    registry = Registry(load_entry_points=False)
    registry.add("segmenter", "components", ComponentSegmenter)
    with pytest.raises(SelrosError, match=r"segmenter.params.erosion: unknown key; valid keys: erosion_px"):
        registry.create("segmenter", "components", {"erosion": 3})


def test_hook_module_registers_lazily_and_broken_targets_fail_clearly():
    module = types.ModuleType("fake_distribution")

    @hookimpl
    def selros_plugins():
        return [PluginSpec("segmenter", "missing", "no_such_module_xyz:Thing", "never importable")]

    module.selros_plugins = selros_plugins
    registry = Registry(load_entry_points=False)
    registry.register(module, distribution="fake-dist")
    assert registry.spec("segmenter", "missing").distribution == "fake-dist"
    with pytest.raises(SelrosError, match="failed to import no_such_module_xyz:Thing"):
        registry.create("segmenter", "missing")


def test_target_of_wrong_kind_is_rejected():
    registry = Registry(load_entry_points=False)
    registry.add("detector", "not-a-detector", ComponentSegmenter)
    with pytest.raises(SelrosError, match="is not a ObjectDetector class"):
        registry.create("detector", "not-a-detector")


def test_hook_that_raises_is_reported_and_others_still_load():
    bad, good = types.ModuleType("bad"), types.ModuleType("good")

    @hookimpl
    def broken():
        raise RuntimeError("boom")

    @hookimpl
    def fine():
        return [PluginSpec("segmenter", "ok", "core_fixtures:ComponentSegmenter")]

    bad.selros_plugins, good.selros_plugins = broken, fine
    registry = Registry(load_entry_points=False)
    registry.register(bad, "bad-dist")
    registry.register(good, "good-dist")
    assert registry.names("segmenter") == ["ok"]
    assert any("boom" in b.error and b.distribution == "bad-dist" for b in registry.broken)


def test_core_defaults_come_through_entry_points():
    registry = Registry()
    assert registry.spec("interpreter", "room-info").distribution == "selros-core"
    assert registry.spec("merger", "adjacency").distribution == "selros-core"


def test_listing_plugins_imports_no_heavy_dependency():
    code = ("import sys; from selros_core.cli import main; main(['plugins', '--json']);"
            "heavy = [m for m in ('torch', 'transformers', 'litellm', 'ai2thor', 'ray') if m in sys.modules];"
            "assert not heavy, heavy")
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert completed.returncode == 0, completed.stderr
