# The same as selros_release.yaml, with an LLM through litellm. The model comes
# from the environment, and so does the provider's API key (never put keys here):
#   export SELROS_LLM_MODEL=openai/gpt-4o-mini OPENAI_API_KEY=...
#   selros eval examples/selros_release_litellm.yaml --dataset selros-release:../shared/data/selros30-dev --out out/release-llm
# For a local OpenAI-compatible server add api_base, e.g. --set backend.params.api_base=http://localhost:8000/v1
# To keep the answers for exact, free re-evaluation, wrap the backend in a replay
# cassette: backend: {name: replay, params: {path: out/release.cassette.json, mode: record,
#   inner: {name: litellm, params: {model_env: SELROS_LLM_MODEL}}}}
name: selros-release-litellm
description: release VRF segmentation + object lists -> room info -> hierarchical query (LLM via litellm) -> merge
segmenter: null   # the release gives S
detector: null    # and O_s
interpreter: {name: room-info}
labeler: {name: hierarchical, params: {mode: selros, prompt_version: v2, max_retries: 2}}  # v1: the first release's prompts (docs/llm.md)
backend:
  name: litellm
  params:
    model_env: SELROS_LLM_MODEL
    temperature: 0.0
    max_tokens: 2048
    timeout_s: 60
    retries: 3
    concurrency: 4
# The merger of selros_release.yaml before shared_objects, with first guesses as
# evidence (an LLM's own room-level answers; docs/llm.md compares the merges on the
# recorded answers, shared_objects among them).
merger: {name: adjacency, params: {fragment_m2: 1.0, wide_border_share: 1.0, first_guesses: true}}
