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
typical_area_m2: {Kitchen: 10, LivingRoom: 20, Bedroom: 12, Bathroom: 5}
area_log_sd: 0.45

# Below this area a space is a fragment of a neighbouring room, not a room of
# its own (the smallest real rooms, a WC or a box room, have about 2-3 m²).
minimum_room_area_m2: 2.5

# How many rooms of each type a home has: probability of 0, 1, 2, 3, ... rooms.
# Nearly every home has one kitchen; most have one living room (some none, some
# two); bedrooms and bathrooms vary. Rounded, and in line with the room counts of
# the 40 public ProcTHOR houses in ../shared/data/procthor (not a benchmark set).
# Counts past the end of a list take its last value.
count_probabilities:
  Kitchen: [0.05, 0.85, 0.08, 0.02]
  LivingRoom: [0.15, 0.65, 0.15, 0.05]
  Bedroom: [0.1, 0.3, 0.3, 0.2, 0.1]
  Bathroom: [0.05, 0.45, 0.3, 0.15, 0.05]

# Log-odds of "two neighbouring segments are one room", by the kind of their
# shared border (opening: long shared border; passage: narrow, doorway-like;
# corner: they only touch).
boundary_log_odds: {opening: 0.0, passage: -0.5, corner: -2.0}
