"""Hand-made segment facts shared by the semantic tests."""

import pytest

from selros_core import Boundary, RoomInfo, SegmentFacts


def make_segment(seg_id, objects, area_m2=10.0, neighbours=(), length_m=4.0, width_m=2.5):
    """A segment with ``neighbours`` given as (id, kind, length_m) triples."""
    boundaries = [Boundary(neighbour=n, kind=kind, length_m=length) for n, kind, length in neighbours]
    info = RoomInfo(id=seg_id, area_m2=area_m2, area_pct=0.0, length_m=length_m, width_m=width_m,
                    adjacent=[b.neighbour for b in boundaries], boundaries=boundaries)
    return SegmentFacts(info=info, objects=list(objects))


def make_home():
    """Four segments: a bathroom, a bedroom cut in two by a wide opening, and a kitchen."""
    return [
        make_segment(1, ["toilet", "bath_mat", "sink", "chair"], area_m2=4.5, neighbours=[(2, "passage", 0.9)]),
        make_segment(2, ["bed", "pillow", "lamp", "chair"], area_m2=7.0,
                neighbours=[(1, "passage", 0.9), (3, "opening", 2.4), (4, "passage", 1.0)]),
        make_segment(3, ["bed", "dresser", "alarm_clock", "chair"], area_m2=5.5, neighbours=[(2, "opening", 2.4)]),
        make_segment(4, ["refrigerator", "stove_burner", "bowl", "chair"], area_m2=9.0, neighbours=[(2, "passage", 1.0)]),
    ]


@pytest.fixture
def segment():
    return make_segment


@pytest.fixture
def home():
    return make_home()
