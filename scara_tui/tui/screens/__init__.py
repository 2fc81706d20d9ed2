"""Textual screens, one per file; styles in the ``.tcss`` beside each."""
