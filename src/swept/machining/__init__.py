"""Machining: cutters swept along G-code programs."""
