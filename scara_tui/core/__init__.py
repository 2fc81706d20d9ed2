"""Shared foundations below every layer: errors, units, file I/O, text lines."""
