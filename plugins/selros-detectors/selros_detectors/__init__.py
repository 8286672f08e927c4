"""Open-vocabulary object detectors on RGB frames for SeLRoS (OWL-ViT through transformers)."""
