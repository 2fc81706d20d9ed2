"""Headless sub-commands of ``scara-tui``.

Each module here exposes ``HELP: str``, ``configure(parser)`` to add its arguments and
``execute(args) -> int`` returning the process exit code (see :mod:`scara_tui.exitcodes`).
"""
