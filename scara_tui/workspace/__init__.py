"""A workspace folder: its files, the robot and cell it names, recovery files."""
