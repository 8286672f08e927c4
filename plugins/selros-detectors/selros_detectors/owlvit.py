"""The ``owlvit`` detector: OWL-ViT open-vocabulary detection on rendered frames, through ``transformers``.

torch and transformers are imported the first time frames are detected, never
when the plugin is listed or its parameters validated.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator
from selros_core import DetectedObject, ObjectDetector, Scene, SelrosError, View

from .boxes import decode_owlvit
from .vocabulary import load_vocabulary

DEFAULT_MODEL = "google/owlvit-base-patch32"


class OwlVitDetector(ObjectDetector):
    """OWL-ViT: every vocabulary label is a text query; boxes scored per query, thresholded, NMS-filtered."""

    class Params(BaseModel):
        model_config = ConfigDict(extra="forbid")

        model: str = Field(DEFAULT_MODEL, description="a local directory saved with save_pretrained (model and "
                                                      "processor), or a Hugging Face hub id found in the cache")
        allow_download: bool = Field(False, description="let transformers download a hub model missing from the "
                                                        "cache (off: weights are never fetched at run time)")
        cache_dir: str | None = Field(None, description="Hugging Face cache directory to look in (default: "
                                                        "transformers' own, HF_HOME / HF_HUB_CACHE)")
        vocabulary: str | None = Field(None, description="text file, one label (or 'label = query phrase') per "
                                                         "line; default: the shipped household vocabulary")
        query_template: str = Field("a photo of a {}", description="text query for each label phrase; {} is "
                                                                   "replaced by the phrase")
        score_threshold: float = Field(0.1, ge=0, le=1, description="detections scoring below are dropped")
        nms_iou: float = Field(0.3, ge=0, le=1, description="IoU above which the lower-scoring of two boxes is "
                                                            "suppressed")
        nms_across_labels: bool = Field(True, description="boxes of different labels suppress each other too "
                                                          "(synonymous queries such as sofa / couch)")
        max_detections: int = Field(50, gt=0, description="at most this many detections per view")
        batch_size: int = Field(4, gt=0, description="views per forward pass (4: the four views of a viewpoint "
                                                     "in one pass)")
        device: str = Field("auto", description="torch device: auto (cuda when available, else cpu), cpu, cuda, "
                                                "cuda:1, ...")

        @field_validator("query_template")
        @classmethod
        def _has_slot(cls, template: str) -> str:
            if template.count("{}") != 1:
                raise ValueError("query_template must contain {} exactly once, e.g. 'a photo of a {}'")
            return template

    def __init__(self, params: BaseModel | None = None) -> None:
        super().__init__(params)
        self.vocabulary = load_vocabulary(self.params.vocabulary)
        self.queries = [self.params.query_template.format(entry.phrase) for entry in self.vocabulary]
        self._model: Any = None
        self._processor: Any = None
        self._device: Any = None
        self._query_embeds: Any = None
        self._query_mask: Any = None

    def detect(self, scene: Scene, views: list[View]) -> list[list[DetectedObject]]:
        if scene.render is None:
            raise SelrosError(f"detector owlvit needs rendered frames, but scene {scene.id} cannot render views; "
                              "use an environment that renders (ai2thor) or a detector that reads the scene "
                              "(visibility)")
        return self.detect_frames([scene.render(view) for view in views])

    def detect_frames(self, frames: list[np.ndarray]) -> list[list[DetectedObject]]:
        """Detect the vocabulary in RGB frames ((H, W, 3) uint8), ``batch_size`` frames per forward pass."""
        for index, frame in enumerate(frames):
            if not (isinstance(frame, np.ndarray) and frame.ndim == 3 and frame.shape[2] == 3
                    and frame.dtype == np.uint8):
                shape = getattr(frame, "shape", None)
                raise SelrosError(f"frame {index} for owlvit must be an (H, W, 3) uint8 RGB array, got "
                                  f"{type(frame).__name__} of shape {shape}")
        self._load()
        results: list[list[DetectedObject]] = []
        for start in range(0, len(frames), self.params.batch_size):
            batch = frames[start:start + self.params.batch_size]
            logits, boxes = self._predict(batch)
            decoded = decode_owlvit(logits, boxes, [frame.shape[:2] for frame in batch], self.params.score_threshold,
                                    self.params.nms_iou, self.params.nms_across_labels, self.params.max_detections)
            for image in decoded:
                results.append([DetectedObject(label=self.vocabulary[label].label, score=round(float(score), 6),
                                               box=tuple(round(float(v), 2) for v in box))
                                for box, score, label in zip(image.boxes, image.scores, image.labels)])
        return results

    def _predict(self, batch: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """Logits (B, patches, queries) and boxes (B, patches, 4; centre x, y, width, height in 0..1) of a batch.

        The same computation as ``OwlViTForObjectDetection.forward`` with the text
        queries embedded once per detector instead of once per image and pass: the
        vision tower runs on the batch, the class and box heads on its features.
        """
        import torch

        pixel_values = self._processor(images=list(batch), return_tensors="pt")["pixel_values"].to(self._device)
        with torch.inference_mode():
            feature_map, _ = self._model.image_embedder(pixel_values=pixel_values)
            count, height, width, hidden = feature_map.shape
            image_features = feature_map.reshape(count, height * width, hidden)
            query_embeds = self._query_embeds.expand(count, -1, -1)
            query_mask = self._query_mask.expand(count, -1)
            logits, _ = self._model.class_predictor(image_features, query_embeds, query_mask)
            boxes = self._model.box_predictor(image_features, feature_map)
        return logits.float().cpu().numpy(), boxes.float().cpu().numpy()

    def _embed_queries(self) -> None:
        """Embed the vocabulary's text queries once: normalised projections, as the detection forward pass does."""
        import torch

        text = self._processor(text=self.queries, return_tensors="pt", truncation=True)
        input_ids = text["input_ids"].to(self._device)
        with torch.inference_mode():
            features = self._model.owlvit.get_text_features(input_ids=input_ids,
                                                            attention_mask=text["attention_mask"].to(self._device))
            embeds = getattr(features, "pooler_output", features)
            embeds = embeds / torch.linalg.norm(embeds, ord=2, dim=-1, keepdim=True)
        self._query_embeds = embeds.unsqueeze(0)
        self._query_mask = (input_ids[:, 0] > 0).unsqueeze(0)

    def _load(self) -> None:
        if self._model is not None:
            return
        import torch
        from transformers import OwlViTForObjectDetection, OwlViTProcessor

        self._device = resolve_device(self.params.device, torch)
        source, local = model_source(self.params.model)
        options = {"local_files_only": local or not self.params.allow_download, "cache_dir": self.params.cache_dir}
        try:
            model = OwlViTForObjectDetection.from_pretrained(source, **options)
            processor = OwlViTProcessor.from_pretrained(source, **options)
        except (OSError, ValueError) as error:
            reason = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
            raise SelrosError(missing_model_message(self.params.model, local, self.params.cache_dir,
                                                    self.params.allow_download, reason)) from None
        self._model = model.to(self._device).eval()
        self._processor = processor
        self._embed_queries()


def model_source(model: str) -> tuple[str, bool]:
    """Where a ``model`` parameter points: (an existing local directory, True) or (a hub id, False).

    A value that looks like a path (absolute, ``./``, ``~``, or ending in a
    separator) but is not a directory is an error, never a hub look-up.
    """
    path = Path(model).expanduser()
    if path.is_dir():
        return str(path), True
    if model.startswith(("/", ".", "~")) or model.endswith("/") or model.count("/") > 1:
        raise SelrosError(f"owlvit model directory {path} does not exist; give a directory saved with "
                          f"save_pretrained (model and processor) or a Hugging Face hub id such as {DEFAULT_MODEL}")
    return model, False


def missing_model_message(model: str, local: bool, cache_dir: str | None, allow_download: bool, reason: str) -> str:
    """One sentence naming where the model was looked for and how to provide it."""
    if local:
        return (f"owlvit model directory {Path(model).expanduser()} does not hold an OWL-ViT model and processor "
                f"saved with save_pretrained ({reason})")
    from huggingface_hub import constants

    cache = Path(cache_dir).expanduser() if cache_dir else Path(constants.HF_HUB_CACHE)
    if allow_download:
        return f"owlvit model {model!r} could not be downloaded into the Hugging Face cache {cache} ({reason})"
    return (f"owlvit model {model!r} is not a local directory (looked at {Path(model).resolve()}) and not in the "
            f"Hugging Face cache {cache}; download it beforehand (huggingface-cli download {model}), give a local "
            "directory, or set allow_download: true")


def resolve_device(device: str, torch: Any) -> Any:
    """The torch device for a ``device`` parameter ("auto" picks cuda when available)."""
    if device == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    try:
        resolved = torch.device(device)
    except (RuntimeError, TypeError):
        raise SelrosError(f"owlvit device {device!r} is not a torch device; use auto, cpu, cuda or cuda:N") from None
    if resolved.type == "cuda" and not torch.cuda.is_available():
        raise SelrosError(f"owlvit device {device!r} asked for, but this torch has no CUDA GPU; use device: cpu "
                          "or auto")
    return resolved
