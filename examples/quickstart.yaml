# The main job: one generated home, the whole offline chain, no downloads.
#   selros run examples/quickstart.yaml --out out/quickstart
name: quickstart
description: embedded home simulator -> VRF -> visibility observations -> offline reasoner -> merge
input:
  environment:
    name: home-simulator
    params: {seed: 7}
segmenter: {name: vrf}
viewpoint: {method: inside}
detector: {name: visibility}
interpreter: {name: room-info}
labeler: {name: hierarchical, params: {mode: selros}}
backend: {name: offline}
merger: {name: adjacency}
