# SeLRoS on the authors' release layout: their VRF segmentations and Detic object
# lists as input, the offline reasoner (no network) for the hierarchical query,
# then the adjacency merger.
#   selros eval examples/selros_release.yaml --dataset selros-release:../shared/data/selros30-dev --out out/release
# `selros eval` takes the homes from --dataset; each home already has S and O_s,
# so segmentation and detection are skipped.
name: selros-release-offline
description: release VRF segmentation + object lists -> room info -> hierarchical query (offline reasoner) -> merge
segmenter: null   # the release gives S
detector: null    # and O_s
interpreter: {name: room-info}
labeler: {name: hierarchical, params: {mode: selros}}
backend: {name: offline}
merger: {name: adjacency}
