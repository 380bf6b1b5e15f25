"""Figures of coverage plans and runs (DESIGN §7, §8)."""
