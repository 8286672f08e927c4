"""What the home simulator furnishes each room type with: real footprints, heights and what stands on them.

Sizes are typical household dimensions in metres (the ProcTHOR asset database's
objects have similar ones); object types use the AI2-THOR / ProcTHOR names so the
simulator's observations read like the ProcTHOR reader's.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal


@dataclass(frozen=True)
class Furniture:
    """One kind of furniture a room may get.

    ``width`` runs along the wall it stands against (for ``wall`` placement) or along
    x (``center``); ``depth`` is perpendicular to it. ``count`` is the inclusive range
    of how many, drawn when the item is present (``probability``). ``small`` lists the
    small objects that may stand on it, ``chairs`` how many chairs stand around it.
    ``min_room_area`` keeps big items out of small rooms.
    """

    type: str
    width: float
    depth: float
    height: float
    placement: Literal["wall", "center", "wall-object"]
    probability: float = 1.0
    count: tuple[int, int] = (1, 1)
    small: tuple[str, ...] = ()
    chairs: tuple[int, int] = (0, 0)
    min_room_area: float = 0.0


PAINTING = Furniture("Painting", 0.8, 0.03, 0.65, "wall-object", 0.7, (1, 2))

CATALOGUE: dict[str, tuple[Furniture, ...]] = {
    "Bedroom": (
        Furniture("Bed", 1.5, 2.05, 0.9, "wall", 1.0, small=("Pillow", "Pillow", "TeddyBear", "Laptop", "Book")),
        Furniture("Dresser", 1.1, 0.5, 1.0, "wall", 0.85,
                  small=("Television", "Statue", "Vase", "Box", "Watch", "KeyChain", "AlarmClock")),
        Furniture("SideTable", 0.5, 0.4, 0.55, "wall", 0.7, (1, 2),
                  small=("AlarmClock", "DeskLamp", "CellPhone", "Book", "Mug")),
        Furniture("Desk", 1.2, 0.65, 0.78, "wall", 0.45, small=("Laptop", "Book", "Pen", "Pencil", "DeskLamp", "CD"),
                  chairs=(1, 1), min_room_area=10.0),
        Furniture("ShelvingUnit", 0.8, 0.35, 1.8, "wall", 0.3, small=("Book", "Box", "Statue", "BasketBall")),
        Furniture("ArmChair", 0.85, 0.8, 0.9, "wall", 0.25, min_room_area=12.0),
        Furniture("FloorLamp", 0.45, 0.45, 1.85, "wall", 0.3),
        Furniture("GarbageCan", 0.35, 0.35, 0.55, "wall", 0.35),
        Furniture("HousePlant", 0.45, 0.45, 1.0, "wall", 0.25),
        Furniture("DogBed", 0.9, 0.8, 0.2, "wall", 0.1),
        PAINTING,
    ),
    "LivingRoom": (
        Furniture("Sofa", 2.1, 0.9, 0.85, "wall", 1.0, small=("Pillow", "RemoteControl", "Newspaper")),
        Furniture("TVStand", 1.3, 0.5, 0.65, "wall", 0.8, small=("Television", "RemoteControl", "Vase")),
        Furniture("CoffeeTable", 1.1, 0.6, 0.42, "center", 0.7,
                  small=("RemoteControl", "Book", "Newspaper", "Vase", "Candle", "Laptop")),
        Furniture("DiningTable", 1.7, 0.9, 0.77, "center", 0.5, small=("Plate", "Bowl", "Candle", "Vase", "Laptop"),
                  chairs=(2, 6), min_room_area=18.0),
        Furniture("ArmChair", 0.9, 0.8, 0.9, "wall", 0.6, (1, 2)),
        Furniture("SideTable", 0.5, 0.4, 0.55, "wall", 0.5, small=("DeskLamp", "Statue", "Book")),
        Furniture("ShelvingUnit", 0.9, 0.35, 1.8, "wall", 0.4, small=("Book", "Statue", "Vase", "Box")),
        Furniture("FloorLamp", 0.45, 0.45, 1.85, "wall", 0.45),
        Furniture("HousePlant", 0.5, 0.5, 1.1, "wall", 0.35),
        Furniture("GarbageCan", 0.35, 0.35, 0.55, "wall", 0.2),
        PAINTING,
    ),
    "Kitchen": (
        Furniture("CounterTop", 2.2, 0.62, 0.94, "wall", 1.0, (1, 3),
                  small=("StoveBurner", "Microwave", "Toaster", "CoffeeMachine", "Bowl", "Plate", "Knife", "Bread",
                         "Apple", "Egg", "Tomato", "SoapBottle", "Pot", "Pan", "Kettle", "SaltShaker")),
        Furniture("Fridge", 0.85, 0.75, 1.85, "wall", 1.0),
        Furniture("DiningTable", 1.4, 0.85, 0.77, "center", 0.5, small=("Plate", "Bowl", "Cup", "Apple", "Bread"),
                  chairs=(2, 4), min_room_area=12.0),
        Furniture("ShelvingUnit", 0.8, 0.35, 1.6, "wall", 0.35, small=("Bowl", "Plate", "Pot", "Vase")),
        Furniture("GarbageCan", 0.4, 0.4, 0.6, "wall", 0.6),
        Furniture("Stool", 0.4, 0.4, 0.6, "center", 0.2, (1, 2)),
        Furniture("HousePlant", 0.45, 0.45, 1.0, "wall", 0.15),
        PAINTING,
    ),
    "Bathroom": (
        Furniture("Toilet", 0.5, 0.7, 0.8, "wall", 1.0, small=("ToiletPaper",)),
        Furniture("Sink", 0.8, 0.55, 0.95, "wall", 1.0, small=("Faucet", "SoapBottle", "SoapBar", "Candle")),
        Furniture("Bathtub", 1.7, 0.75, 0.6, "wall", 0.6, small=("SoapBar", "Cloth"), min_room_area=5.5),
        Furniture("GarbageCan", 0.3, 0.3, 0.45, "wall", 0.8),
        Furniture("Plunger", 0.15, 0.15, 0.5, "wall", 0.6),
        Furniture("LaundryHamper", 0.45, 0.35, 0.6, "wall", 0.2),
        Furniture("WashingMachine", 0.7, 0.7, 0.95, "wall", 0.15, min_room_area=7.0),
        Furniture("Mirror", 0.7, 0.03, 0.9, "wall-object", 0.6),
        PAINTING,
    ),
}

CHAIR = Furniture("Chair", 0.45, 0.5, 0.87, "center")

SMALL_OBJECT_SIZE = 0.15
