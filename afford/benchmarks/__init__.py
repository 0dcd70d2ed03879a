"""Scripts that print figures: ``python -m afford.benchmarks.NAME``."""
