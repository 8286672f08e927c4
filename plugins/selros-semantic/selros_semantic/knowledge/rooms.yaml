# Room-level commonsense used by the offline reasoner (homes in the style of
# ProcTHOR: kitchens, living rooms, bedrooms, bathrooms). Everyday figures for
# homes, not fitted to any dataset.

# A priori share of each type among the rooms of a home (used for a segment
# that shows no evidence at all).
type_prior: {Kitchen: 0.2, LivingRoom: 0.25, Bedroom: 0.3, Bathroom: 0.25}

# Typical floor area of a whole room, m² (median of a log-normal; the spread is
# area_log_sd in natural-log units). A segment is often only part of a room, so
# the reasoner applies this to its merged rooms, and to single segments only
# when they are at least minimum_room_area_m2.
# A bathroom with a tub or shower and a toilet has 5-8 m²; larger ones are not rare.
typical_area_m2: {Kitchen: 10, LivingRoom: 20, Bedroom: 12, Bathroom: 6}
area_log_sd: 0.45

# Below this area a space is a fragment of a neighbouring room, not a room of
# its own (the smallest real rooms, a WC or a box room, have about 2-3 m²).
minimum_room_area_m2: 2.5

# How many rooms of each type the mapped part of a home has: probability of 0,
# 1, 2, 3, ... rooms. Most homes have one kitchen and at least one bathroom, but
# a robot's map may cover only part of a home, so "none in this map" is not
# rare (0.15; in ProcTHOR's tiny-train houses, not a benchmark set, 6 of 20
# have no kitchen and 7 of 20 no bathroom): the prior must never turn a room
# whose objects say otherwise (a toilet) into the missing kitchen. Most have one living room (some none, some
# two); bedrooms and bathrooms vary. Rounded; past the end of a list each further
# room is less likely by the ratio of the list's last two entries (a probability
# must fall, or ten kitchens would cost no more than three).
count_probabilities:
  Kitchen: [0.15, 0.75, 0.08, 0.02]
  LivingRoom: [0.15, 0.65, 0.15, 0.05]
  Bedroom: [0.1, 0.3, 0.3, 0.2, 0.1]
  Bathroom: [0.15, 0.35, 0.3, 0.15, 0.05]

# Log-odds of "two neighbouring segments are one room", by the kind of their
# shared border (opening: long shared border; passage: narrow, doorway-like;
# corner: they only touch).
boundary_log_odds: {opening: 0.0, passage: -0.5, corner: -2.0}
