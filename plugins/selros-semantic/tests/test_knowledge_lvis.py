"""The packaged object table: well-formed, on its weight scale, and reachable from Detic's LVIS spellings."""

from importlib import resources

import numpy as np
import yaml

from selros_core import ROOM_TYPES
from selros_semantic.knowledge import load_knowledge, normalise_object_name

SCALE = {0.5, 1.0, 1.5, 2.0, 3.0}


def _raw_table():
    return yaml.safe_load((resources.files("selros_semantic") / "knowledge" / "objects.yaml").read_text("utf-8"))


def test_every_entry_is_reachable_and_on_the_scale():
    raw = _raw_table()
    objects, aliases = raw["objects"], raw["aliases"]
    for name, weights in objects.items():
        assert normalise_object_name(name) == name, f"{name} is not in normalised form, so no label reaches it"
        assert weights and set(weights.values()) <= SCALE, name
    for alias, target in aliases.items():
        assert normalise_object_name(alias) == alias and alias not in objects, alias
        assert target in objects, f"alias {alias} points to {target}, which has no entry"


def test_the_lvis_name_with_a_space_resolves_to_the_computer_monitor():
    knowledge = load_knowledge()
    monitor = knowledge.weights("monitor_(computer_equipment)")
    assert monitor is not None
    np.testing.assert_array_equal(knowledge.weights("monitor_(computer_equipment) computer_monitor"), monitor)


def test_lvis_spellings_reach_their_entries():
    knowledge = load_knowledge()
    for lvis, same_as in [("saltshaker", "salt_shaker"), ("Tabasco_sauce", "hot_sauce"), ("highchair", "high_chair"),
                          ("washbasin", "sink"), ("tinfoil", "aluminum_foil"), ("coat_hanger", "clothes_hanger")]:
        np.testing.assert_array_equal(knowledge.weights(lvis), knowledge.weights(same_as), err_msg=lvis)
    for lvis, room_type in [("dental_floss", "Bathroom"), ("Band_Aid", "Bathroom"), ("first-aid_kit", "Bathroom"),
                            ("colander", "Kitchen"), ("bread-bin", "Kitchen"), ("lamb-chop", "Kitchen"),
                            ("Christmas_tree", "LivingRoom"), ("poker_(fire_stirring_tool)", "LivingRoom"),
                            ("pajamas", "Bedroom"), ("iron_(for_clothing)", "Bedroom")]:
        weights = knowledge.weights(lvis)
        assert weights is not None and ROOM_TYPES[int(np.argmax(weights))] == room_type, lvis
    for everywhere_or_not_in_homes in ["person", "table", "dog", "car_(automobile)", "umbrella"]:
        assert knowledge.weights(everywhere_or_not_in_homes) is None, everywhere_or_not_in_homes
