"""The ``scara-tui`` command line: the entry point and the headless commands."""
