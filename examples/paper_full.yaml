# The paper's full setup: a ProcTHOR house rendered by AI2-THOR, the 2D map from the
# agent's reachable positions, VRF segmentation, an open-vocabulary detector (OWL-ViT;
# the paper used Detic, which does not install from PyPI: see
# plugins/selros-detectors/README.md) on four rendered views per segment, the
# hierarchical query answered by an LLM through litellm, and the adjacency merge.
#
# It needs what these machines do not have (docs/perception.md): an AI2-THOR Unity
# build, a GPU for CloudRendering (and, better, for OWL-ViT), OWL-ViT weights in a local
# directory or the Hugging Face cache, and an LLM with its key in the environment:
#   huggingface-cli download google/owlvit-base-patch32          # once, where there is internet
#   export SELROS_LLM_MODEL=openai/gpt-4o-mini OPENAI_API_KEY=...
#   selros run examples/paper_full.yaml --out out/paper-full \
#     --set input.environment.params.house=../shared/data/procthor/tiny-val.jsonl.gz \
#     --set input.environment.params.local_executable_path=$HOME/thor/thor-CloudRendering
# Keys never go into a recipe: litellm reads OPENAI_API_KEY / ANTHROPIC_API_KEY / ...,
# or the variable that backend.params.api_key_env names.
# Ground-truth objects instead of OWL-ViT: --set detector.name=ai2thor-metadata --set detector.params={}
name: paper-full
description: ProcTHOR house in AI2-THOR -> reachable map -> VRF -> OWL-ViT on 4 rendered views -> hierarchical query (litellm) -> merge
input:
  environment:
    name: ai2thor
    params:
      house: houses/house.json          # a ProcTHOR house .json, or a .jsonl / .jsonl.gz with house_index
      house_index: 0
      local_executable_path: null       # the AI2-THOR Unity executable (required unless allow_download: true)
      platform: CloudRendering          # headless on a Vulkan GPU; Linux64 with x_display on an X server
      width: 600
      height: 600
      field_of_view: 90
      grid_size: 0.25                   # reachable-position grid, metres
      visibility_distance: 5.0
      horizon: 0
      map_source: reachable             # the paper's 2D map from GetReachablePositions
      resolution: 0.02                  # 50 px per metre, as the paper's maps
      ground_truth: true                # room masks and types from the house file (for metrics.json)
segmenter: {name: vrf}
viewpoint: {method: inside}             # the paper takes the segment's pixel mean: --set viewpoint.method=mean
detector:
  name: owlvit
  params:
    model: google/owlvit-base-patch32   # found in the Hugging Face cache, or give a local directory
    allow_download: false
    score_threshold: 0.1
    nms_iou: 0.3
    batch_size: 4                       # the four views of a viewpoint in one forward pass
    device: auto
interpreter: {name: room-info}
labeler: {name: hierarchical, params: {mode: selros, max_retries: 2}}
backend:
  name: litellm
  params:
    model_env: SELROS_LLM_MODEL         # e.g. openai/gpt-4o-mini, anthropic/claude-sonnet-4-5, ollama_chat/llama3.1
    api_base: null                      # e.g. http://localhost:8000/v1 for a local OpenAI-compatible server
    temperature: 0.0
    max_tokens: 2048
    timeout_s: 60
    retries: 3
    concurrency: 4
merger: {name: adjacency}
