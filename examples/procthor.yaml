# The full offline chain on real ProcTHOR houses (read without AI2-THOR):
#   selros eval examples/procthor.yaml --dataset procthor:../shared/data/procthor/tiny-val.jsonl.gz --out out/procthor
# Each house becomes a 0.02 m/px map with its furniture, ground-truth rooms and
# objects; VRF over-segments it, the visibility detector observes each segment from
# a point inside it in eight directions, the offline reasoner labels the segments
# (hierarchical query) and the adjacency merger joins segments of one room.
# With noise: --set detector.params.miss_rate=0.2 --set detector.params.false_positive_rate=0.2
# Segmenter parameters for ProcTHOR-like homes at 0.02 m/px, chosen on tiny-train (the dev set) and
# checked on tiny-val: VRF's default doorway_threshold (0.1) cuts inside furnished rooms, more pieces
# than the reasoner joins; 0.7 with pieces up to 20 m2 merged for sharing much border gives mean IoU
# of S' 88.3 / 80.6 (train / val) against 82.7 / 73.8 with the defaults (plugins/selros-segmenters/README.md).
# vrf's learned merge of adjacent pieces (on by default since issue 12, for reachable-position maps) is off
# here, with the border rule it replaced (merge_border_fraction 0.2): on tiny-train S' IoU 89.7 without it
# against 88.8 with it. Its split of open cells (on by default since issue 12, for rows of cubicles in floor
# plans) is off here: on tiny-train it raised S' IoU / MSIoU 89.7 / 83.1 -> 90.2 / 83.9 but lowered the label
# accuracy 94.8 -> 93.0 % (more pieces, some labelled wrong), and issue 11 asks none of the three to fall.
# (On tiny-val, held out: 86.0 / 78.7 / 89.7 % -> 88.0 / 81.7 / 87.6 %.)
name: procthor-offline
description: ProcTHOR house -> VRF -> visibility observations -> offline reasoner (hierarchical) -> merge
segmenter: {name: vrf, params: {doorway_threshold: 0.7, max_merge_area_m2: 20, merge_border_fraction: 0.2,
                              merge_score_threshold: null, max_cell_opening_m: 0}}
# Eight overlapping views (45 deg apart, 90 deg field of view) see every object twice from each viewpoint,
# while a detector's false labels rarely recur, so a label reported once is doubted more (false_label_share
# 0.5). The detections are located (viewpoint.assign: location, the default): each counts for the segment it
# stands in. Room areas: the ProcTHOR variant of the room priors (medians of tiny-train's rooms).
viewpoint: {method: inside, headings: [0, 45, 90, 135, 180, 225, 270, 315]}
detector: {name: visibility, params: {fov_deg: 90, range_m: 8, min_angular_size_deg: 3, min_visible_share: 0.6}}
interpreter: {name: room-info}
labeler: {name: hierarchical, params: {mode: selros}}
backend: {name: offline, params: {rooms_knowledge: procthor, false_label_share: 0.5}}
merger: {name: adjacency}
