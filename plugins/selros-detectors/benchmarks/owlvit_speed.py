"""Seconds per viewpoint (four views) of the owlvit detector with the OWL-ViT B/32 architecture.

The weights are random (no weights can be downloaded here), so the detections are
meaningless, but the work per forward pass is that of google/owlvit-base-patch32:
768 px images, 576 patches, one 16-token text query per vocabulary label.

    python plugins/selros-detectors/benchmarks/owlvit_speed.py [--device cpu] [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time

import numpy as np
from selros_detectors.owlvit import OwlVitDetector
from selros_detectors.random_model import save_random_owlvit


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--device", default="auto")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--size", type=int, default=600, help="frame width and height in pixels")
    args = parser.parse_args()
    import torch

    rng = np.random.default_rng(0)
    frames = [rng.integers(0, 256, (args.size, args.size, 3), dtype=np.uint8) for _ in range(4)]
    with tempfile.TemporaryDirectory() as folder:
        model = save_random_owlvit(folder, "base-patch32")
        for batch_size in (4, 1):
            detector = OwlVitDetector(OwlVitDetector.Params(model=str(model), device=args.device,
                                                            batch_size=batch_size))
            start = time.perf_counter()
            detector.detect_frames(frames[:1])
            load_and_first = time.perf_counter() - start
            times = []
            for _ in range(args.repeats):
                start = time.perf_counter()
                detector.detect_frames(frames)
                times.append(time.perf_counter() - start)
            print(f"device={detector._device} threads={torch.get_num_threads()} queries={len(detector.queries)} "
                  f"frames=4x{args.size}x{args.size} batch_size={batch_size}: "
                  f"{statistics.median(times):.2f} s per viewpoint (median of {args.repeats}; "
                  f"load + first frame {load_and_first:.2f} s)")


if __name__ == "__main__":
    main()
