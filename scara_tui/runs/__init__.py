"""UI-free run services shared by the TUI and the CLI: reading inputs, planning,
simulating, run records, saved runs, playback and the evaluation view model."""
