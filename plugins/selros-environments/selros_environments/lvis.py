"""What Detic (LVIS vocabulary) calls the objects of a ProcTHOR home, and where those objects stand.

Knowledge, written down from what the objects are, not fitted: for each AI2-THOR /
ProcTHOR object type (the simulator uses the same names), the room types it is
found in and the LVIS names a detector may report for it, with the chance that one
report of the object includes that name (parts such as a handle or a faucet come
with the object; a look-alike name is a confusion), and how conspicuous the object is (its
salience class: large furniture, chair-sized things, hand-held things). ``FIXTURES`` are parts of the
house itself (doors, lights, sockets) that are in every room; ``HALLUCINATIONS``
are LVIS names of things no ProcTHOR home has, which an open-vocabulary detector
still reports from time to time.
"""

from __future__ import annotations

from functools import lru_cache

KITCHEN, LIVING, BED, BATH = "Kitchen", "LivingRoom", "Bedroom", "Bathroom"
ANY_ROOM = (KITCHEN, LIVING, BED, BATH)

# object type -> (room types it stands in, ((LVIS name, chance per report), ...))
OBJECT_NAMES: dict[str, tuple[tuple[str, ...], tuple[tuple[str, float], ...]]] = {
    "AlarmClock": ((BED,), (("alarm_clock", 0.8), ("clock", 0.4))),
    "Apple": ((KITCHEN,), (("apple", 0.9), ("tomato", 0.1))),
    "ArmChair": ((LIVING, BED), (("armchair", 0.8), ("chair", 0.4), ("cushion", 0.3))),
    "BaseballBat": ((BED,), (("baseball_bat", 0.8),)),
    "BasketBall": ((BED,), (("basketball", 0.8), ("ball", 0.3))),
    "Bathtub": ((BATH,), (("bathtub", 0.9), ("faucet", 0.3))),
    "Bed": ((BED,), (("bed", 0.95), ("pillow", 0.5), ("quilt", 0.3), ("headboard", 0.3), ("blanket", 0.2),
                     ("mattress", 0.1), ("bedspread", 0.1))),
    "Book": ((LIVING, BED), (("book", 0.9), ("notebook", 0.1))),
    "Bottle": ((KITCHEN,), (("bottle", 0.9),)),
    "Bowl": ((KITCHEN, LIVING), (("bowl", 0.9),)),
    "Box": ((LIVING, BED), (("box", 0.9),)),
    "Bread": ((KITCHEN,), (("bread", 0.8),)),
    "Candle": ((LIVING, BATH), (("candle", 0.9), ("candle_holder", 0.2))),
    "CD": ((BED,), (("compact_disk", 0.5),)),
    "CellPhone": ((LIVING, BED), (("cellular_telephone", 0.8),)),
    "Chair": ((KITCHEN, LIVING, BED), (("chair", 0.95),)),
    "Cloth": ((BED, BATH), (("towel", 0.5), ("rag", 0.3))),
    "CoffeeMachine": ((KITCHEN,), (("coffee_maker", 0.9),)),
    "CoffeeTable": ((LIVING,), (("coffee_table", 0.8), ("table", 0.4))),
    "CounterTop": ((KITCHEN,), (("cabinet", 0.8), ("drawer", 0.6), ("handle", 0.5), ("knob", 0.3), ("sink", 0.3),
                                ("stove", 0.3), ("oven", 0.3),
                                ("dishwasher", 0.1))),
    "Cup": ((KITCHEN,), (("cup", 0.9), ("mug", 0.2))),
    "Desk": ((BED, LIVING), (("desk", 0.8), ("table", 0.3), ("drawer", 0.3))),
    "DeskLamp": ((LIVING, BED), (("lamp", 0.8), ("lampshade", 0.5), ("table_lamp", 0.3))),
    "DiningTable": ((KITCHEN, LIVING), (("dining_table", 0.9), ("table", 0.3), ("tablecloth", 0.1))),
    "DishSponge": ((KITCHEN,), (("sponge", 0.8),)),
    "DogBed": ((LIVING, BED), (("dog_bed", 0.4), ("cushion", 0.4))),
    "Dresser": ((BED, LIVING), (("dresser", 0.7), ("drawer", 0.6), ("chest_of_drawers_(furniture)", 0.3),
                                ("knob", 0.3), ("handle", 0.3), ("armoire", 0.1))),
    "Dumbbell": ((BED,), (("dumbbell", 0.8),)),
    "Egg": ((KITCHEN,), (("egg", 0.8),)),
    "Faucet": ((KITCHEN, BATH), (("faucet", 0.9),)),
    "FloorLamp": ((LIVING, BED), (("lamp", 0.9), ("lampshade", 0.6))),
    "Footstool": ((BED, BATH), (("footstool", 0.6), ("stool", 0.4), ("ottoman", 0.2))),
    "Fork": ((KITCHEN,), (("fork", 0.8),)),
    "Fridge": ((KITCHEN,), (("refrigerator", 0.95), ("handle", 0.3))),
    "GarbageCan": (ANY_ROOM, (("trash_can", 0.9),)),
    "HandTowel": ((BATH,), (("towel", 0.8), ("bath_towel", 0.2))),
    "HandTowelHolder": ((BATH,), (("towel_rack", 0.8),)),
    "HousePlant": (ANY_ROOM, (("flowerpot", 0.8), ("flower_arrangement", 0.2), ("vase", 0.2))),
    "Kettle": ((KITCHEN,), (("kettle", 0.6), ("teakettle", 0.4))),
    "KeyChain": ((LIVING, BED), (("key", 0.5),)),
    "Knife": ((KITCHEN,), (("knife", 0.8),)),
    "Ladle": ((KITCHEN,), (("ladle", 0.7), ("wooden_spoon", 0.2))),
    "Laptop": ((LIVING, BED), (("laptop_computer", 0.9), ("computer_keyboard", 0.2))),
    "LaundryHamper": ((BED, BATH), (("clothes_hamper", 0.5), ("basket", 0.4))),
    "Lettuce": ((KITCHEN,), (("lettuce", 0.8), ("cabbage", 0.2))),
    "LightSwitch": (ANY_ROOM, (("switch", 0.4),)),
    "Microwave": ((KITCHEN,), (("microwave_oven", 0.95),)),
    "Mirror": ((BATH, BED), (("mirror", 0.9),)),
    "Mug": ((KITCHEN,), (("mug", 0.8), ("cup", 0.4))),
    "Newspaper": ((LIVING,), (("newspaper", 0.8), ("magazine", 0.3))),
    "Ottoman": ((LIVING,), (("ottoman", 0.8), ("footstool", 0.2))),
    "Painting": (ANY_ROOM, (("painting", 0.9), ("poster", 0.2))),
    "Pan": ((KITCHEN,), (("frying_pan", 0.8),)),
    "PaperTowelRoll": ((KITCHEN, BATH), (("paper_towel", 0.8),)),
    "Pen": ((LIVING, BED), (("pen", 0.7),)),
    "Pencil": ((LIVING, BED), (("pencil", 0.7),)),
    "PepperShaker": ((KITCHEN,), (("pepper_mill", 0.5), ("saltshaker", 0.3))),
    "Pillow": ((LIVING, BED), (("pillow", 0.8), ("cushion", 0.5))),
    "Plate": ((KITCHEN, LIVING), (("plate", 0.8),)),
    "Plunger": ((BATH,), (("plunger", 0.5),)),
    "Pot": ((KITCHEN,), (("pot", 0.8), ("saucepan", 0.2))),
    "Potato": ((KITCHEN,), (("potato", 0.8),)),
    "RemoteControl": ((LIVING, BED), (("remote_control", 0.9),)),
    "RoomDecor": ((LIVING,), (("figurine", 0.4), ("vase", 0.3), ("statue_(sculpture)", 0.3))),
    "Safe": ((KITCHEN, LIVING, BED), (("safe", 0.5), ("box", 0.4))),
    "SaltShaker": ((KITCHEN,), (("saltshaker", 0.6),)),
    "ScrubBrush": ((BATH,), (("scrubbing_brush", 0.7),)),
    "ShelvingUnit": ((KITCHEN, LIVING, BED), (("shelf", 0.6), ("bookcase", 0.4), ("cabinet", 0.2))),
    "ShowerCurtain": ((BATH,), (("shower_curtain", 0.9), ("curtain", 0.3))),
    "ShowerHead": ((BATH,), (("shower_head", 0.8),)),
    "SideTable": ((LIVING, BED), (("table", 0.5), ("nightstand", 0.4), ("drawer", 0.3))),
    "Sink": ((KITCHEN, BATH), (("sink", 0.9), ("faucet", 0.5), ("washbasin", 0.3))),
    "SoapBar": ((BATH,), (("soap", 0.8),)),
    "SoapBottle": ((KITCHEN, BATH), (("soap", 0.5), ("dispenser", 0.4), ("bottle", 0.3))),
    "Sofa": ((LIVING,), (("sofa", 0.95), ("cushion", 0.6), ("pillow", 0.3))),
    "Spatula": ((KITCHEN,), (("spatula", 0.7),)),
    "Spoon": ((KITCHEN,), (("spoon", 0.7),)),
    "SprayBottle": ((BATH, KITCHEN), (("spray_bottle", 0.6), ("bottle", 0.4))),
    "StoveBurner": ((KITCHEN,), (("stove", 0.8), ("oven", 0.3), ("knob", 0.2))),
    "Statue": ((LIVING,), (("statue_(sculpture)", 0.7), ("figurine", 0.4))),
    "Stool": ((KITCHEN,), (("stool", 0.8), ("chair", 0.3))),
    "Television": ((LIVING, BED), (("television_set", 0.95),)),
    "TeddyBear": ((BED,), (("teddy_bear", 0.9), ("toy", 0.2))),
    "TennisRacket": ((BED,), (("tennis_racket", 0.8),)),
    "TissueBox": ((LIVING, BED, BATH), (("tissue_paper", 0.6), ("box", 0.3))),
    "Toaster": ((KITCHEN,), (("toaster", 0.9),)),
    "Toilet": ((BATH,), (("toilet", 0.95), ("cistern", 0.3))),
    "ToiletPaper": ((BATH,), (("toilet_tissue", 0.9),)),
    "ToiletPaperHanger": ((BATH,), (("toilet_tissue", 0.4), ("towel_rack", 0.2))),
    "Tomato": ((KITCHEN,), (("tomato", 0.9),)),
    "Towel": ((BATH,), (("towel", 0.8), ("bath_towel", 0.4))),
    "TowelHolder": ((BATH,), (("towel_rack", 0.8),)),
    "TVStand": ((LIVING,), (("cabinet", 0.5), ("drawer", 0.3), ("table", 0.2))),
    "VacuumCleaner": ((BED,), (("vacuum_cleaner", 0.7),)),
    "Vase": ((KITCHEN, LIVING), (("vase", 0.9), ("flowerpot", 0.2))),
    "WashingMachine": ((BATH,), (("automatic_washer", 0.8),)),
    "Watch": ((LIVING, BED), (("watch", 0.6),)),
    "WateringCan": ((LIVING,), (("watering_can", 0.6),)),
    "WineBottle": ((KITCHEN,), (("wine_bottle", 0.8), ("bottle", 0.4))),
}

# how conspicuous an object is to a detector looking around a room, from what it is (not fitted): large
# furniture and appliances that fill part of the view from anywhere in the room, objects of chair or
# appliance size, and things held in one hand (the default); the visibility of a class is relative to
# a medium object (the detector model raises it to a fitted power)
SALIENCE_VISIBILITY = {"large": 4.0, "medium": 1.0, "small": 0.25}
LARGE_TYPES = frozenset({
    "ArmChair", "Bathtub", "Bed", "CoffeeTable", "CounterTop", "Desk", "DiningTable", "Dresser", "Fridge",
    "ShelvingUnit", "ShowerCurtain", "Sofa", "Television", "Toilet", "TVStand", "WashingMachine",
})
MEDIUM_TYPES = frozenset({
    "Chair", "CoffeeMachine", "DogBed", "FloorLamp", "Footstool", "GarbageCan", "HousePlant", "LaundryHamper",
    "Microwave", "Mirror", "Ottoman", "Painting", "Safe", "SideTable", "Sink", "Stool", "StoveBurner",
    "VacuumCleaner",
})


def salience_class(object_type: str) -> str:
    """``large``, ``medium`` or ``small`` (the default): how conspicuous an object of this type is."""
    return "large" if object_type in LARGE_TYPES else "medium" if object_type in MEDIUM_TYPES else "small"


def visibility(object_type: str) -> float:
    """:data:`SALIENCE_VISIBILITY` of the type's salience class."""
    return SALIENCE_VISIBILITY[salience_class(object_type)]


# parts of the house in every room, reported with no object behind them in the scene
FIXTURES: tuple[str, ...] = (
    "doorknob", "hinge", "handle", "knob", "lightbulb", "wall_socket", "thermostat", "vent", "curtain", "doormat",
    "lamp", "lampshade", "painting", "cushion", "box", "flowerpot", "vase",
)

# LVIS names of things that no ProcTHOR home has (animals, vehicles, outdoor and sports gear, food and
# curiosities beyond the ProcTHOR set): what an open-vocabulary detector reports from nothing
HALLUCINATIONS: tuple[str, ...] = (
    "airplane", "bird", "butterfly", "dragonfly", "hummingbird", "bat_(animal)", "frog", "dolphin", "cat", "dog",
    "fish", "owl", "duck", "horse", "kite", "frisbee", "balloon", "beachball", "surfboard", "boat", "oar", "buoy",
    "car_(automobile)", "bicycle", "blimp", "windmill", "traffic_light", "street_sign", "streetlight", "parasol",
    "umbrella", "ladder", "sawhorse", "tripod", "easel", "pole", "ski_pole", "mallet", "screwdriver", "hose",
    "tarp", "cone", "pumpkin", "watermelon", "melon", "gourd", "lemon", "banana", "pizza", "doughnut", "cookie",
    "cake", "magnet", "pinecone", "seashell", "globe", "heart", "cube", "tag", "card", "clipboard", "corkboard",
    "suitcase", "backpack", "handbag", "hatbox", "piggy_bank", "dollhouse", "gargoyle", "musical_instrument",
    "tambourine", "triangle_(musical_instrument)", "tennis_ball", "projectile_(weapon)", "person", "shirt",
    "hookah", "birdbath", "lantern", "oil_lamp", "chandelier", "spotlight", "pendulum", "bullhorn", "antenna",
    "aquarium", "fishbowl", "speaker_(stero_equipment)", "printer", "projector", "camera", "telephone",
)


@lru_cache(maxsize=1)
def label_rooms() -> dict[str, frozenset[str]]:
    """LVIS name -> the room types where an object reported under that name stands (fixtures: every room)."""
    rooms: dict[str, set[str]] = {}
    for object_rooms, names in OBJECT_NAMES.values():
        for name, _ in names:
            rooms.setdefault(name, set()).update(object_rooms)
    for name in FIXTURES:
        rooms.setdefault(name, set()).update(ANY_ROOM)
    return {name: frozenset(types) for name, types in rooms.items()}
