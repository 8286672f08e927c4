import pytest

from selros_core import SelrosError
from selros_core.recipe import apply_overrides, load_recipe, parse_recipe


def test_defaults_are_the_embedded_pipeline():
    recipe = parse_recipe({"input": {"environment": {"name": "home-simulator"}}})
    assert (recipe.segmenter.name, recipe.detector.name, recipe.labeler.name, recipe.backend.name,
            recipe.merger.name, recipe.interpreter.name) == (
        "vrf", "visibility", "hierarchical", "offline", "adjacency", "room-info")
    assert recipe.viewpoint.method == "inside"


def test_overrides_parse_yaml_scalars_and_create_nested_keys():
    data = apply_overrides({"segmenter": {"name": "vrf"}},
                           ["segmenter.params.min_area=2.5", "labeler.params.mode=obj_info", "viewpoint.method=mean",
                            "detector=null"])
    assert data["segmenter"]["params"]["min_area"] == 2.5
    assert data["labeler"]["params"]["mode"] == "obj_info"
    assert data["detector"] is None
    recipe = parse_recipe({"input": {"map": {"path": "m.yaml"}}}, overrides=["viewpoint.method=mean"])
    assert recipe.viewpoint.method == "mean"


def test_override_without_equals_is_rejected():
    with pytest.raises(SelrosError, match="not of the form dotted.key=value"):
        apply_overrides({}, ["segmenter.name"])


def test_unknown_key_names_the_yaml_path_and_valid_keys(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("input:\n  map: {path: m.yaml, resolutoin: 0.05}\n")
    with pytest.raises(SelrosError) as error:
        load_recipe(path)
    assert "input.map.resolutoin: unknown key; valid keys: path, resolution" in str(error.value)


def test_stage_typo_names_valid_stages(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("segmentor: {name: vrf}\n")
    with pytest.raises(SelrosError, match="segmentor: unknown key; valid keys: name, description, input, segmenter"):
        load_recipe(path)


def test_a_stage_or_a_map_may_be_given_by_name_alone():
    recipe = parse_recipe({"segmenter": "distance", "detector": None, "input": {"map": "office.yaml"}})
    assert recipe.segmenter.name == "distance" and recipe.segmenter.params == {}
    assert recipe.detector is None and str(recipe.input.map.path) == "office.yaml"
    with pytest.raises(SelrosError, match=r"segmenter: .*must be a plugin name or \{name: PLUGIN, params: "
                                          r"\{\.\.\.\}\}, got 3"):
        parse_recipe({"segmenter": 3})
    with pytest.raises(SelrosError, match=r"input.map: .*must be a map file path or \{path: FILE"):
        parse_recipe({"input": {"map": ["a.png"]}})


def test_a_bad_override_is_blamed_on_the_overrides_and_a_number_for_a_string_explained(tmp_path):
    path = tmp_path / "r.yaml"
    path.write_text("segmenter: {name: vrf}\n")
    with pytest.raises(SelrosError, match=r"r\.yaml with its --set overrides is invalid: foo: unknown key"):
        load_recipe(path, ["foo=1"])
    with pytest.raises(SelrosError, match=r"name: Input should be a valid string \(--set values are read as YAML"):
        load_recipe(path, ["name=123"])
    # blamed on the overrides also where the error's path is not the key that was set
    with pytest.raises(SelrosError, match=r"r\.yaml with its --set overrides is invalid: bogus: unknown key"):
        load_recipe(path, ["bogus.key=1"])
    path.write_text("segmenter: {name: vrf}\ndetector: null\n")
    with pytest.raises(SelrosError, match=r"r\.yaml with its --set overrides is invalid: detector.name: Field"):
        load_recipe(path, ["detector.params.x=1"])  # a stage switched off has no plugin whose params to set
    with pytest.raises(SelrosError, match=r"r\.yaml is invalid: segmentor"):
        path.write_text("segmentor: {name: vrf}\n")
        load_recipe(path, ["name=x"])


def test_input_needs_exactly_one_source():
    with pytest.raises(SelrosError, match="exactly one of input.map or input.environment"):
        parse_recipe({"input": {}})


def test_missing_and_malformed_recipe_files(tmp_path):
    with pytest.raises(SelrosError, match="does not exist"):
        load_recipe(tmp_path / "nope.yaml")
    broken = tmp_path / "broken.yaml"
    broken.write_text("segmenter: [unclosed\n")
    with pytest.raises(SelrosError, match="not valid YAML"):
        load_recipe(broken)
    scalar = tmp_path / "scalar.yaml"
    scalar.write_text("42\n")
    with pytest.raises(SelrosError, match="must be a YAML mapping"):
        load_recipe(scalar)


def test_name_defaults_to_file_stem(tmp_path):
    path = tmp_path / "my_method.yaml"
    path.write_text("segmenter: {name: distance}\n")
    assert load_recipe(path).name == "my_method"


def test_an_override_of_a_left_out_or_named_stage_keeps_its_plugin():
    left_out = parse_recipe({"input": {"environment": "home-simulator"}}, overrides=[
        "segmenter.params.min_room_area_m2=2", "merger.params.fragment_m2=1"])
    assert left_out.segmenter.name == "vrf" and left_out.segmenter.params == {"min_room_area_m2": 2}
    assert left_out.merger.name == "adjacency" and left_out.merger.params == {"fragment_m2": 1}
    named = parse_recipe({"input": {"environment": "home-simulator"}, "segmenter": "voronoi"},
                         overrides=["segmenter.params.min_room_area_m2=2"])
    assert named.segmenter.name == "voronoi" and named.segmenter.params == {"min_room_area_m2": 2}
    with pytest.raises(SelrosError, match="segmenter.name"):  # a stage switched off has no plugin to set
        parse_recipe({"input": {"environment": "home-simulator"}, "segmenter": None},
                     overrides=["segmenter.params.min_room_area_m2=2"])
