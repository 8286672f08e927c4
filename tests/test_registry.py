import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from pydantic import BaseModel, ConfigDict

from selros_core import Segmenter, SelrosError
from selros_core.hookspecs import hookimpl
from selros_core.registry import PluginSpec, Registry, default_registry, use_registry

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
    with pytest.raises(SelrosError, match="unknown segmenter plugin 'component' \\(did you mean 'components'\\?\\)"):
        registry.create("segmenter", "component")
    with pytest.raises(SelrosError, match="no plugin is named 'componets' \\(did you mean 'components'\\?\\)"):
        registry.find("componets")


def test_bad_params_name_the_field_and_valid_keys():
    registry = Registry(load_entry_points=False)
    registry.add("segmenter", "components", ComponentSegmenter)
    with pytest.raises(SelrosError, match=r"segmenter.params.erosion: unknown key; valid keys: erosion_px"):
        registry.create("segmenter", "components", {"erosion": 3})


def test_a_plugin_built_directly_checks_a_dict_of_params_like_a_recipe():
    segmenter = ComponentSegmenter({"erosion_px": 3})
    assert segmenter.params.erosion_px == 3
    assert ComponentSegmenter().params == ComponentSegmenter.Params()
    with pytest.raises(SelrosError, match=r"^ComponentSegmenter params.erosion: unknown key; valid keys: erosion_px$"):
        ComponentSegmenter({"erosion": 3})
    with pytest.raises(SelrosError, match=r"^ComponentSegmenter params must be a dict or ComponentSegmenter.Params, "
                                          r"got str$"):
        ComponentSegmenter("erosion_px=3")

    class Other(BaseModel):
        erosion: int = 3

    with pytest.raises(SelrosError, match=r"params.erosion: unknown key"):  # another plugin's Params
        ComponentSegmenter(Other())


def test_a_parameter_given_to_a_plugin_without_parameters_says_it_takes_none():
    class Plain(Segmenter):  # no Params of its own: the base class's empty NoParams
        def segment(self, occupancy):
            return occupancy.free.astype(np.int32)

    registry = Registry(load_entry_points=False)
    registry.add("segmenter", "plain", Plain)
    with pytest.raises(SelrosError, match=r"segmenter.params.x: unknown key; this takes no parameters"):
        registry.create("segmenter", "plain", {"x": 1})


def test_a_misspelt_parameter_is_refused_even_when_the_params_model_would_ignore_it():
    class Lenient(Segmenter):
        class Params(BaseModel):  # pydantic's default config ignores unknown keys
            width_m: float = 1.0

        def segment(self, occupancy):
            return occupancy.free.astype(np.int32)

    class Open(Lenient):
        class Params(BaseModel):
            model_config = ConfigDict(extra="allow")  # its author asked for extra keys
            width_m: float = 1.0

    registry = Registry(load_entry_points=False)
    registry.add("segmenter", "lenient", Lenient)
    registry.add("segmenter", "open", Open)
    with pytest.raises(SelrosError, match=r"^segmenter.params.widht_m: unknown key; valid keys: width_m$"):
        registry.create("segmenter", "lenient", {"widht_m": 3})
    assert registry.create("segmenter", "lenient", {"width_m": 3}).params.width_m == 3
    assert registry.create("segmenter", "open", {"widht_m": 3}).params.model_extra == {"widht_m": 3}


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


def test_a_hook_function_without_hookimpl_is_listed_as_broken():
    module = types.ModuleType("forgetful_distribution")

    def selros_plugins():  # @hookimpl forgotten: pluggy would skip it without a word
        return [PluginSpec("segmenter", "forgotten", "selros_segmenters.vrf:VRFSegmenter", "never listed")]

    module.selros_plugins = selros_plugins
    registry = Registry(load_entry_points=False)
    registry.register(module, distribution="forgetful-dist")
    assert [(b.distribution, b.error) for b in registry.broken] == [(
        "forgetful-dist", "its selros_plugins function is not marked @hookimpl (from selros_core.hookspecs import "
        "hookimpl), so it registers nothing")]
    assert "forgotten" not in registry.names("segmenter")


def test_target_of_wrong_kind_is_rejected():
    registry = Registry(load_entry_points=False)
    registry.register(hook_module("wrong", PluginSpec("detector", "not-a-detector", "core_fixtures:ComponentSegmenter")),
                      "wrong-dist")
    with pytest.raises(SelrosError, match="is not a subclass of selros_core.ObjectDetector"):
        registry.create("detector", "not-a-detector")
    with pytest.raises(SelrosError, match="detector plugin 'not-a-detector' must be a class subclassing "
                                          "selros_core.ObjectDetector, got <class"):
        registry.add("detector", "not-a-detector", ComponentSegmenter)
    with pytest.raises(SelrosError, match="unknown plugin kind 'segmentor'; valid kinds: segmenter, detector"):
        registry.add("segmentor", "components", ComponentSegmenter)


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
            "heavy = [m for m in ('torch', 'transformers', 'litellm', 'ai2thor', 'ray', 'numpy', 'pydantic', 'cv2',"
            " 'scipy', 'matplotlib') if m in sys.modules];"
            "assert not heavy, heavy")
    completed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert completed.returncode == 0, completed.stderr


def test_every_kind_has_a_base_class():
    from selros_core.interfaces import KINDS as BASE_CLASSES
    from selros_core.registry import KINDS

    assert tuple(BASE_CLASSES) == KINDS


def hook_module(name: str, *specs: PluginSpec, api=None) -> types.ModuleType:
    module = types.ModuleType(name)

    @hookimpl
    def selros_plugins():
        return list(specs)

    module.selros_plugins = selros_plugins
    if api is not None:
        module.SELROS_PLUGIN_API = api
    return module


def test_plugin_written_for_another_api_version_is_listed_broken_not_registered():
    from selros_core import PLUGIN_API_VERSION

    registry = Registry(load_entry_points=False)
    spec = PluginSpec("segmenter", "future", "core_fixtures:ComponentSegmenter")
    registry.register(hook_module("future_plugin", spec, api=PLUGIN_API_VERSION + 1), distribution="future-dist")
    registry.register(hook_module("bad_declaration", spec, api="one"), distribution="odd-dist")
    registry.register(hook_module("float_declaration", spec, api=1.0), distribution="Float_Dist")
    registry.register(hook_module("current", PluginSpec("segmenter", "now", "core_fixtures:ComponentSegmenter"),
                                  api=(PLUGIN_API_VERSION, PLUGIN_API_VERSION + 1)), distribution="now-dist")
    assert registry.names("segmenter") == ["now"]
    errors = {b.distribution: b.error for b in registry.broken}
    assert f"written for plugin API {PLUGIN_API_VERSION + 1}" in errors["future-dist"]
    assert f"provides plugin API {PLUGIN_API_VERSION}" in errors["future-dist"]
    assert "SELROS_PLUGIN_API must be an integer" in errors["odd-dist"]
    assert "got 1.0" in errors["float-dist"]
    with pytest.raises(SelrosError, match="future_plugin from future-dist failed to load .*plugin API"):
        registry.spec("segmenter", "future")


def test_a_builtin_name_stays_builtin_and_the_other_is_reachable_by_its_qualified_name():
    registry = Registry(load_entry_points=False)
    third = PluginSpec("segmenter", "components", "core_fixtures:NearestObjectDetector", "imitation")
    builtin = PluginSpec("segmenter", "components", "core_fixtures:ComponentSegmenter", "ours")
    for order in (0, 1):  # the outcome does not depend on discovery order
        registry = Registry(load_entry_points=False)
        modules = [(hook_module("acme", third), "acme-tools"), (hook_module("ours", builtin), "selros-segmenters")]
        for module, distribution in modules[::1 if order else -1]:
            registry.register(module, distribution=distribution)
        assert registry.spec("segmenter", "components").distribution == "selros-segmenters"
        assert registry.spec("segmenter", "acme-tools:components").summary == "imitation"
        assert registry.spec("segmenter", "Acme_Tools:components").summary == "imitation"
        [clash] = registry.clashes
        assert clash.winner.distribution == "selros-segmenters"
        assert [s.qualified_name for s in clash.shadowed] == ["acme-tools:components"]
        report = registry.report()
        [entry] = report["plugins"]["segmenter"]
        assert entry["shadows"] == ["acme-tools:components"] and entry["builtin"]
        assert report["clashes"][0]["winner"] == "selros-segmenters:components"


def test_a_clash_between_third_parties_refuses_the_plain_name():
    registry = Registry(load_entry_points=False)
    spec = PluginSpec("segmenter", "blobs", "core_fixtures:ComponentSegmenter")
    registry.register(hook_module("a", spec), distribution="a-dist")
    registry.register(hook_module("b", spec), distribution="b-dist")
    assert registry.names("segmenter") == []
    with pytest.raises(SelrosError, match="'blobs' is registered by several distributions; name the one you mean: "
                                          "a-dist:blobs or b-dist:blobs"):
        registry.create("segmenter", "blobs")
    assert isinstance(registry.create("segmenter", "b-dist:blobs"), ComponentSegmenter)
    assert registry.report()["clashes"][0]["winner"] is None


def test_one_distribution_registering_a_name_twice_is_reported():
    registry = Registry(load_entry_points=False)
    first = PluginSpec("segmenter", "twice", "core_fixtures:ComponentSegmenter", "first")
    registry.register(hook_module("m", first, PluginSpec("segmenter", "twice", "x:Y", "second")), "dup-dist")
    assert registry.spec("segmenter", "twice").summary == "first"
    assert any("registers segmenter 'twice' more than once" in b.error for b in registry.broken)


def test_adding_a_name_again_replaces_the_in_process_plugin():
    from core_fixtures import NearestObjectDetector

    registry = Registry(load_entry_points=False)
    registry.add("detector", "nearest", NearestObjectDetector)
    registry.add("detector", "nearest", NearestObjectDetector, summary="again")
    assert registry.clashes == [] and registry.spec("detector", "nearest").summary == "again"
    assert registry.spec("detector", "in-process:nearest").distribution == "in-process"


def test_find_resolves_a_name_across_kinds_and_asks_for_the_kind_when_ambiguous():
    from core_fixtures import FixedEnvironment

    registry = Registry(load_entry_points=False)
    registry.add("segmenter", "components", ComponentSegmenter)
    registry.add("segmenter", "shared", ComponentSegmenter)
    registry.add("environment", "shared", FixedEnvironment)
    assert registry.find("components").kind == "segmenter"
    assert registry.find("environment/shared").kind == "environment"
    with pytest.raises(SelrosError, match="'shared' names plugins of several kinds; write one of "
                                          "environment/shared, segmenter/shared"):
        registry.find("shared")
    with pytest.raises(SelrosError, match="no plugin is named 'nothing'"):
        registry.find("nothing")


SEGMENTER_MODULE = '''
import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from selros_core import PluginSpec, Segmenter
from selros_core.hookspecs import hookimpl

SELROS_PLUGIN_API = {api}


class HalvesSegmenter(Segmenter):
    """Left and right half of the free space ({distribution})."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")
        split: float = Field(0.5, gt=0, lt=1, description="where the map is cut, as a share of its width")

    def segment(self, occupancy):
        cut = int(occupancy.shape[1] * self.params.split)
        labels = np.where(occupancy.free, 1, 0).astype(np.int32)
        labels[:, cut:] *= 2
        return labels


@hookimpl
def selros_plugins():
    return [PluginSpec("segmenter", "halves", f"{{__name__}}:HalvesSegmenter", "halves"),
            PluginSpec("backend", "offline", f"{{__name__}}:HalvesSegmenter", "an imitation of the built-in")]
'''


def install_distribution(site: Path, distribution: str, module: str, source: str) -> None:
    """A distribution as pip leaves it: a module and a .dist-info folder with METADATA and entry points."""
    (site / f"{module}.py").write_text(source)
    info = site / f"{module}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {distribution}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(f"[selros]\n{module} = {module}\n")


def selros(site, *argv, cwd=None):
    import os

    env = {**os.environ, "PYTHONPATH": str(site)}
    return subprocess.run([sys.executable, "-m", "selros_core.cli", *argv], capture_output=True, text=True,
                          env=env, cwd=cwd, timeout=120)


def test_clashes_and_api_versions_of_installed_distributions(tmp_path):
    import json

    import cv2
    import numpy as np

    site = tmp_path / "site"
    site.mkdir()
    for distribution, module, api in (("acme-tools", "acme_tools", 1), ("zeta_Tools", "zeta_tools", 1),
                                      ("future-tools", "future_tools", 99)):
        install_distribution(site, distribution, module,
                             SEGMENTER_MODULE.format(api=api, distribution=distribution))
    listed = selros(site, "plugins", "--json")
    assert listed.returncode == 0, listed.stderr
    report = json.loads(listed.stdout)
    offline = next(e for e in report["plugins"]["backend"] if e["name"] == "offline")
    assert offline["distribution"] == "selros-semantic"  # the built-in keeps its name
    assert offline["shadows"] == ["acme-tools:offline", "zeta-tools:offline"]
    halves = next(c for c in report["clashes"] if c["name"] == "halves")
    assert halves["winner"] is None and halves["shadowed"] == ["acme-tools:halves", "zeta-tools:halves"]
    assert [b["distribution"] for b in report["broken"]] == ["future-tools"]
    assert "written for plugin API 99" in report["broken"][0]["error"]

    refused_params = selros(site, "plugins", "--params", "halves")
    assert refused_params.returncode == 2 and "acme-tools:halves or zeta-tools:halves" in refused_params.stderr
    assert "split: float, default 0.5, > 0 and < 1" in selros(site, "plugins", "--params", "acme-tools:halves").stdout

    table = selros(site, "plugins").stdout
    assert "name clash: backend 'offline': selros-semantic:offline keeps it" in table
    assert "name clash: segmenter 'halves': refused" in table and "broken: future_tools (future-tools)" in table

    free = np.zeros((40, 60), np.uint8)
    free[5:35, 5:55] = 255
    cv2.imwrite(str(tmp_path / "map.png"), free)
    refused = selros(site, "segment", "map.png", "--resolution", "0.05", "--algorithm", "halves",
                     "--out", "out.png", cwd=tmp_path)
    assert refused.returncode == 2
    assert "name the one you mean: acme-tools:halves or zeta-tools:halves" in refused.stderr
    chosen = selros(site, "segment", "map.png", "--resolution", "0.05", "--algorithm", "zeta-tools:halves",
                    "--set", "split=0.25", "--out", "out.png", cwd=tmp_path)
    assert chosen.returncode == 0, chosen.stderr
    labels = cv2.imread(str(tmp_path / "out.png"), cv2.IMREAD_UNCHANGED)
    assert sorted(np.unique(labels)) == [0, 1, 2] and labels[20, 14] == 1 and labels[20, 15] == 2


def test_a_missing_recipe_default_names_the_distribution_that_provides_it():
    from selros_core.recipe import Recipe
    from selros_core.registry import RECIPE_DEFAULTS_FROM, default_registry

    recipe = Recipe()
    defaults = {(kind, getattr(recipe, kind).name) for kind in ("segmenter", "detector", "labeler", "backend")}
    assert set(RECIPE_DEFAULTS_FROM) == defaults
    installed = default_registry()
    for (kind, name), distribution in RECIPE_DEFAULTS_FROM.items():
        assert installed.spec(kind, name).distribution == distribution
    with pytest.raises(SelrosError, match=r"unknown detector plugin 'visibility' \(it comes with selros-environments, "
                                          r"which this registry lacks: pip install plugins/selros-environments\)"):
        Registry(load_entry_points=False).create("detector", "visibility")


def test_use_registry_makes_a_registry_the_default_inside_the_block_only():
    before = default_registry()
    mine = Registry(load_entry_points=False)
    mine.add("segmenter", "components", ComponentSegmenter)
    with use_registry(mine) as active:
        assert default_registry() is mine is active
        assert default_registry().names("segmenter") == ["components"]
    assert default_registry() is before
    with pytest.raises(RuntimeError), use_registry(mine):
        raise RuntimeError("a failing block")
    assert default_registry() is before
