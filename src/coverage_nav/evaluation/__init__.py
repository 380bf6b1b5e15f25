"""Figures of coverage plans and runs (docs/architecture.md §7, §8)."""
