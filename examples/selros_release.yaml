# SeLRoS on the authors' release layout: their VRF segmentations and Detic object
# lists as input, the offline reasoner (no network) for the hierarchical query,
# then the adjacency merger with its evidence rule.
#   selros eval examples/selros_release.yaml --dataset selros-release:../shared/data/selros30-dev --out out/release
# `selros eval` takes the homes from --dataset; each home already has S and O_s,
# so segmentation and detection are skipped.
# The backend's area_scale_power and own_labels_per_room and the merger's params
# were chosen by leave-one-home-out cross-validation over the 15 homes of
# selros30-dev (benchmarks/semantic_release.py; docs/semantic.md): these are the
# values that score best over all 15, the figure to expect on other homes is the
# cross-validated one. One exception: first_guesses is false (the cross-validation
# picks true): on the dev homes false keeps every home within 0.8 points of S (true:
# home 22 9.3 below); on 300 release-like corpus homes both give S 69.8 -> S' 72.7 IoU,
# but true leaves 50 homes more than 5 points below their S, false 13.
name: selros-release-offline
description: release VRF segmentation + object lists -> room info -> hierarchical query (offline reasoner) -> evidence merge
segmenter: null   # the release gives S
detector: null    # and O_s
interpreter: {name: room-info}
labeler: {name: hierarchical, params: {mode: selros}}
backend: {name: offline, params: {area_scale_power: 0.5, own_labels_per_room: 14}}
merger: {name: adjacency, params: {fragment_m2: 1.0, wide_border_share: 1.0, first_guesses: false}}
