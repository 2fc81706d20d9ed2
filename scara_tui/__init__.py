"""scara-tui: off-line programming and dynamic simulation of 4-axis SCARA robots."""

__version__ = "0.1.0"
