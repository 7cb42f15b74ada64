"""Evaluation metrics of locomotion agents (the seed papers' metrics)."""
