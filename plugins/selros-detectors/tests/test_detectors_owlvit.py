"""The owlvit detector end to end with a tiny randomly initialised OWL-ViT saved to a local directory.

No weights are downloaded: the model is built from a small OwlViTConfig, the
tokenizer from a character vocabulary (selros_detectors.random_model), and both are
saved with save_pretrained and loaded back through the plugin from that path.
"""

import numpy as np
import pytest
from selros_core import OccupancyMap, Registry, Scene, SelrosError, View
from selros_detectors.boxes import box_iou, non_max_suppression
from selros_detectors.owlvit import OwlVitDetector
from selros_detectors.random_model import save_random_owlvit

torch = pytest.importorskip("torch")
transformers = pytest.importorskip("transformers")

PATCHES = 16  # the tiny architecture: 32 px images in 8 px patches


@pytest.fixture(scope="module")
def tiny_model(tmp_path_factory):
    """Directory holding a tiny random OWL-ViT (2 layers, width 32, 32 px images, 16 patches) and its processor."""
    folder = tmp_path_factory.mktemp("tiny-owlvit")
    model_dir = save_random_owlvit(folder / "model", "tiny")
    vocabulary = folder / "vocabulary.txt"
    vocabulary.write_text("Bed\nSofa\nToilet\nfridge = refrigerator\n")
    return {"model": str(model_dir), "vocabulary": str(vocabulary)}


def frames(count=4, seed=1, height=40, width=60):
    rng = np.random.default_rng(seed)
    return [rng.integers(0, 256, (height, width, 3), dtype=np.uint8) for _ in range(count)]


def detector(tiny_model, **params):
    """The plugin on the tiny model; bare label phrases keep the character-level queries within 16 tokens."""
    options = {"query_template": "{}"} | params
    return OwlVitDetector(OwlVitDetector.Params(model=tiny_model["model"], vocabulary=tiny_model["vocabulary"],
                                                device="cpu", **options))


@pytest.fixture
def forward_passes():
    """Batch sizes of every OWL-ViT vision and text tower pass, recorded by a global torch forward hook."""
    passes = {"OwlViTVisionTransformer": [], "OwlViTTextTransformer": []}

    def record(module, args, output):
        name = type(module).__name__
        if name in passes:
            passes[name].append(output[0].shape[0])

    handle = torch.nn.modules.module.register_module_forward_hook(record)
    yield passes
    handle.remove()


def test_detections_have_vocabulary_labels_scores_above_threshold_and_boxes_inside(tiny_model):
    # the default template makes queries longer than the text model's 16 positions: they are truncated
    owl = detector(tiny_model, query_template="a photo of a {}", score_threshold=0.0, nms_iou=1.0,
                   max_detections=1000)
    results = owl.detect_frames(frames(2) + frames(1, seed=5, height=30, width=80))
    assert len(results) == 3
    for per_view, (height, width) in zip(results, [(40, 60), (40, 60), (30, 80)]):
        # threshold 0 and no suppression: one detection per image patch
        assert len(per_view) == PATCHES
        for detection in per_view:
            assert detection.label in {"Bed", "Sofa", "Toilet", "fridge"}
            assert 0.0 <= detection.score <= 1.0
            x0, y0, x1, y1 = detection.box
            assert 0 <= x0 <= x1 <= width and 0 <= y0 <= y1 <= height
        scores = [d.score for d in per_view]
        assert scores == sorted(scores, reverse=True)


def test_threshold_and_nms_parameters_filter_the_model_s_boxes(tiny_model):
    image = frames(1)
    everything = detector(tiny_model, score_threshold=0.0, nms_iou=1.0, max_detections=1000).detect_frames(image)[0]
    scores = np.array([d.score for d in everything])
    threshold = float(np.median(scores))
    above = detector(tiny_model, score_threshold=threshold, nms_iou=1.0, max_detections=1000).detect_frames(image)[0]
    assert len(above) == int((scores >= threshold).sum())
    assert all(d.score >= threshold for d in above)
    strict = detector(tiny_model, score_threshold=0.0, nms_iou=0.0, max_detections=1000).detect_frames(image)[0]
    assert 0 < len(strict) < len(everything)
    boxes = np.array([d.box for d in strict])
    for index in range(len(boxes)):
        assert (box_iou(boxes[index], np.delete(boxes, index, axis=0)) <= 0.0).all()
    assert strict[0].score == pytest.approx(everything[0].score)
    boxes_all, scores_all = np.array([d.box for d in everything]), np.array([d.score for d in everything])
    labels_all = np.array([d.label for d in everything])
    for across in (True, False):
        kept = detector(tiny_model, score_threshold=0.0, nms_iou=0.4, nms_across_labels=across,
                        max_detections=1000).detect_frames(image)[0]
        expected = non_max_suppression(boxes_all, scores_all, 0.4, None if across else labels_all)
        assert [(d.label, d.score) for d in kept] == [(labels_all[i], scores_all[i]) for i in expected]
    capped = detector(tiny_model, score_threshold=0.0, nms_iou=1.0, max_detections=3).detect_frames(image)[0]
    assert [d.score for d in capped] == [d.score for d in everything[:3]]


def test_detections_equal_those_of_the_model_s_own_forward_pass(tiny_model):
    """The text queries are embedded once; the result must be what OwlViTForObjectDetection.forward computes."""
    from selros_detectors.boxes import decode_owlvit
    from transformers import OwlViTForObjectDetection, OwlViTProcessor

    options = {"score_threshold": 0.0, "nms_iou": 0.5, "max_detections": 1000}
    owl = detector(tiny_model, **options)
    batch = frames(3)
    detections = owl.detect_frames(batch)
    model = OwlViTForObjectDetection.from_pretrained(tiny_model["model"]).eval()
    processor = OwlViTProcessor.from_pretrained(tiny_model["model"])
    inputs = processor(text=[owl.queries] * len(batch), images=batch, return_tensors="pt", truncation=True)
    with torch.inference_mode():
        reference = model(**inputs)
    assert reference.logits.shape == (3, PATCHES, 4)
    expected = decode_owlvit(reference.logits.numpy(), reference.pred_boxes.numpy(),
                             [frame.shape[:2] for frame in batch], options["score_threshold"], options["nms_iou"],
                             True, options["max_detections"])
    for got, want in zip(detections, expected, strict=True):
        assert [d.label for d in got] == [owl.vocabulary[label].label for label in want.labels]
        np.testing.assert_allclose([d.score for d in got], want.scores, atol=1e-4)
        np.testing.assert_allclose([d.box for d in got], want.boxes, atol=0.05)


def test_four_views_go_through_one_forward_pass_and_batching_does_not_change_results(tiny_model, forward_passes):
    params = {"score_threshold": 0.0, "nms_iou": 0.5}
    vision, text = forward_passes["OwlViTVisionTransformer"], forward_passes["OwlViTTextTransformer"]
    together = detector(tiny_model, **params).detect_frames(frames(4))
    assert vision == [4] and text == [4]  # one pass for the four frames; the four queries embedded once, at load
    vision.clear(), text.clear()
    split = detector(tiny_model, batch_size=3, **params)
    apart = split.detect_frames(frames(4))
    split.detect_frames(frames(2))
    assert vision == [3, 1, 2]
    assert text == [4]  # the queries were embedded once, when the model was loaded
    for a, b in zip(together, apart):
        assert [d.label for d in a] == [d.label for d in b]
        np.testing.assert_allclose([d.box for d in a], [d.box for d in b], atol=0.05)


def test_detect_renders_each_view_through_the_scene(tiny_model):
    rendered = []

    def render(view):
        rendered.append(view)
        return np.full((24, 36, 3), int(view.heading) % 256, np.uint8)

    scene = Scene(id="rendering", map=OccupancyMap(cells=np.zeros((4, 4), np.uint8), resolution=0.05),
                  render=render)
    views = [View(x=1.0, y=2.0, heading=h) for h in (0.0, 90.0, 180.0, 270.0)]
    owl = detector(tiny_model, score_threshold=0.0, nms_iou=1.0, max_detections=1000)
    results = owl.detect(scene, views)
    assert rendered == views
    assert [len(per_view) for per_view in results] == [PATCHES] * 4
    assert all(0 <= d.box[2] <= 36 and 0 <= d.box[3] <= 24 for per_view in results for d in per_view)


def test_a_scene_without_renderer_and_bad_frames_are_clear_errors(tiny_model):
    owl = detector(tiny_model)
    scene = Scene(id="map-only", map=OccupancyMap(cells=np.zeros((4, 4), np.uint8), resolution=0.05))
    with pytest.raises(SelrosError, match="scene map-only cannot render views"):
        owl.detect(scene, [View(x=0, y=0, heading=0)])
    with pytest.raises(SelrosError, match=r"frame 1 for owlvit must be an \(H, W, 3\) uint8 RGB array"):
        owl.detect_frames([frames(1)[0], np.zeros((8, 8), np.uint8)])


def test_missing_models_name_where_they_were_looked_for(tiny_model, tmp_path):
    with pytest.raises(SelrosError, match=f"owlvit model directory {tmp_path / 'absent'} does not exist"):
        OwlVitDetector(OwlVitDetector.Params(model=str(tmp_path / "absent"))).detect_frames(frames(1))
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(SelrosError, match=f"{empty} does not hold an OWL-ViT model"):
        OwlVitDetector(OwlVitDetector.Params(model=str(empty))).detect_frames(frames(1))
    cache = tmp_path / "hf-cache"
    with pytest.raises(SelrosError, match=rf"'google/owlvit-base-patch32' is not a local directory .*"
                                          rf"Hugging Face cache {cache}.*allow_download: true"):
        OwlVitDetector(OwlVitDetector.Params(cache_dir=str(cache))).detect_frames(frames(1))
    assert not cache.exists() or not any(cache.rglob("*.safetensors"))


def test_a_cuda_device_without_a_gpu_is_a_clear_error(tiny_model):
    if torch.cuda.is_available():
        pytest.skip("this machine has a CUDA GPU")
    with pytest.raises(SelrosError, match="no CUDA GPU"):
        OwlVitDetector(OwlVitDetector.Params(model=tiny_model["model"], device="cuda")).detect_frames(frames(1))
    with pytest.raises(SelrosError, match="is not a torch device"):
        OwlVitDetector(OwlVitDetector.Params(model=tiny_model["model"], device="gpu0")).detect_frames(frames(1))


def test_recipe_parameters_are_validated_by_the_registry(tiny_model, tmp_path):
    registry = Registry()
    with pytest.raises(SelrosError, match="query_template must contain {} exactly once"):
        registry.create("detector", "owlvit", {"query_template": "a photo"})
    with pytest.raises(SelrosError, match="detector.params.score_threshold: Input should be less than or equal to 1"):
        registry.create("detector", "owlvit", {"score_threshold": 1.5})
    with pytest.raises(SelrosError, match="vocabulary file .* does not exist"):
        registry.create("detector", "owlvit", {"vocabulary": str(tmp_path / "none.txt")})
    owl = registry.create("detector", "owlvit", {"model": tiny_model["model"], "device": "cpu"})
    assert len(owl.queries) > 100 and owl.queries[0] == "a photo of a alarm clock"
