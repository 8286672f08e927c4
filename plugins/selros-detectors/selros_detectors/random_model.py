"""Randomly initialised OWL-ViT models saved like real ones, for tests and speed measurements without weights.

Nothing is downloaded: the tokenizer is a character-level CLIP tokenizer written
here, the model is built from an ``OwlViTConfig``. Detections of such a model are
meaningless; its shapes, batching and speed are those of the architecture.
"""

from __future__ import annotations

import json
import string
from pathlib import Path

ARCHITECTURES = {
    # 2 layers of width 32 on 32 px images: 16 patches, fast enough for unit tests
    "tiny": {"text": {"hidden_size": 32, "intermediate_size": 37, "num_hidden_layers": 2, "num_attention_heads": 4},
             "vision": {"hidden_size": 32, "intermediate_size": 37, "num_hidden_layers": 2, "num_attention_heads": 4,
                        "image_size": 32, "patch_size": 8},
             "projection_dim": 32},
    # the layout of OWL-ViT B/32 (google/owlvit-base-patch32): 768 px images, 576 patches
    "base-patch32": {"text": {"hidden_size": 512, "intermediate_size": 2048, "num_hidden_layers": 12,
                              "num_attention_heads": 8},
                     "vision": {"hidden_size": 768, "intermediate_size": 3072, "num_hidden_layers": 12,
                                "num_attention_heads": 12, "image_size": 768, "patch_size": 32},
                     "projection_dim": 512},
}
TEXT_POSITIONS = 16


def save_random_owlvit(directory: str | Path, architecture: str = "tiny", seed: int = 0) -> Path:
    """Build a random OWL-ViT of an architecture and save model and processor with ``save_pretrained``.

    The box head is scaled down and biased so that boxes stay near the patch grid
    and neighbours overlap, and the logit scale and shift are neutral, so that
    scores spread around 0.5 instead of saturating (random heads give degenerate
    boxes and scores of exactly 0 or 1).

    Parameters
    ----------
    directory : path
        Where to save; created if missing.
    architecture : {"tiny", "base-patch32"}
    seed : int
        torch seed of the random weights.

    Returns
    -------
    Path of the saved model directory (loadable by the ``owlvit`` detector's ``model``).
    """
    import torch
    from transformers import CLIPTokenizer, OwlViTConfig, OwlViTForObjectDetection, OwlViTImageProcessor, \
        OwlViTProcessor

    layout = ARCHITECTURES[architecture]
    target = Path(directory)
    target.mkdir(parents=True, exist_ok=True)
    symbols = string.ascii_lowercase + string.digits + "()_-,.'"
    vocab: dict[str, int] = {}
    for suffix in ("", "</w>"):
        for symbol in symbols:
            vocab[symbol + suffix] = len(vocab)
    vocab["<|startoftext|>"] = len(vocab)
    vocab["<|endoftext|>"] = len(vocab)
    (target / "vocab.json").write_text(json.dumps(vocab))
    (target / "merges.txt").write_text("#version: 0.2\n")
    tokenizer = CLIPTokenizer(str(target / "vocab.json"), str(target / "merges.txt"), model_max_length=TEXT_POSITIONS)
    size = layout["vision"]["image_size"]
    image_processor = OwlViTImageProcessor(size={"height": size, "width": size}, crop_size={"height": size,
                                                                                            "width": size})
    config = OwlViTConfig(
        text_config=layout["text"] | {"vocab_size": len(vocab), "max_position_embeddings": TEXT_POSITIONS,
                                      "bos_token_id": vocab["<|startoftext|>"],
                                      "eos_token_id": vocab["<|endoftext|>"],
                                      "pad_token_id": vocab["<|endoftext|>"]},
        vision_config=layout["vision"], projection_dim=layout["projection_dim"])
    torch.manual_seed(seed)
    model = OwlViTForObjectDetection(config).eval()
    with torch.no_grad():
        model.box_head.dense2.weight.mul_(0.002)
        model.box_head.dense2.bias.copy_(torch.tensor([0.0, 0.0, 1.5, 1.5]))
        for layer in (model.class_head.logit_scale, model.class_head.logit_shift):
            layer.weight.zero_()
            layer.bias.zero_()
    model.save_pretrained(target)
    OwlViTProcessor(image_processor=image_processor, tokenizer=tokenizer).save_pretrained(target)
    return target
