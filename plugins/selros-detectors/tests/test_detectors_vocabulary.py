"""Vocabulary files and the text queries made from labels."""

import pytest
from selros_core import SelrosError
from selros_detectors.vocabulary import label_phrase, load_vocabulary, parse_vocabulary


@pytest.mark.parametrize("label, phrase", [
    ("AlarmClock", "alarm clock"), ("TVStand", "tv stand"), ("CD", "cd"), ("Sofa", "sofa"),
    ("speaker_(stereo_equipment)", "speaker (stereo equipment)"), ("bath_mat", "bath mat"),
    ("HousePlant", "house plant"), ("PaperTowelRoll", "paper towel roll")])
def test_label_phrase_splits_camel_case_and_snake_case(label, phrase):
    assert label_phrase(label) == phrase


def test_parse_reads_labels_phrases_and_comments():
    entries = parse_vocabulary("# a comment\nSofa\n\nCD = compact disc  # inline comment\nbath_mat\n", "test")
    assert [(e.label, e.phrase) for e in entries] == [("Sofa", "sofa"), ("CD", "compact disc"),
                                                      ("bath_mat", "bath mat")]


@pytest.mark.parametrize("text, message", [
    ("Sofa\nSofa\n", "label 'Sofa' already on line 1"),
    ("Sofa\ncouch = sofa\n", "query phrase 'sofa' already on line 1"),
    ("# nothing\n\n", "has no labels"),
    ("= a phrase\n", "line 1: expected 'label'"),
])
def test_parse_rejects_bad_vocabularies(text, message):
    with pytest.raises(SelrosError, match=message):
        parse_vocabulary(text, "test")


def test_shipped_vocabulary_has_ai2thor_types_and_lvis_names():
    entries = {e.label: e.phrase for e in load_vocabulary()}
    for label in ("Bed", "Toilet", "Fridge", "Sofa", "DiningTable", "Television", "speaker_(stereo_equipment)",
                  "nightstand", "refrigerator"):
        assert label in entries
    assert "Floor" not in entries and "Wall" not in entries
    assert entries["speaker_(stereo_equipment)"] == "stereo speaker"


def test_vocabulary_files(tmp_path):
    path = tmp_path / "mine.txt"
    path.write_text("Bed\nLamp\n")
    assert [e.label for e in load_vocabulary(str(path))] == ["Bed", "Lamp"]
    with pytest.raises(SelrosError, match="does not exist"):
        load_vocabulary(str(tmp_path / "missing.txt"))
    (tmp_path / "binary.txt").write_bytes(b"\xff\xfe\x00bad")
    with pytest.raises(SelrosError, match="cannot be read as text"):
        load_vocabulary(str(tmp_path / "binary.txt"))
