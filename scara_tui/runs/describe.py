"""Controller settings in words, for run names, logs and the headless summary."""

from __future__ import annotations

from scara_tui.engine.control import DEFAULT_BANDWIDTH, ControllerConfig


def describe_controller(config: ControllerConfig, *, complete: bool = False) -> str:
    """What differs from the ideal controller, e.g. ``payload unknown, mass +10 %`` (``ideal``
    when nothing does); ``complete`` also names the bandwidth and the payload model always,
    e.g. ``bandwidth 80 rad/s, payload known``."""
    parts = []
    if complete:
        parts.append(f"bandwidth {config.bandwidth:g} rad/s")
    if config.kp is not None or config.kv is not None:
        parts.append("own gains")
    if not config.payload_known:
        parts.append("payload unknown")
    elif complete:
        parts.append("payload known")
    if config.mass_error_pct:
        parts.append(f"mass {config.mass_error_pct:+g} %")
    if config.inertia_error_pct:
        parts.append(f"inertia {config.inertia_error_pct:+g} %")
    for on, name in ((config.compensate_inertia, "no H"), (config.compensate_bias, "no h"),
                     (config.compensate_gravity, "no G")):
        if not on:
            parts.append(name)
    if not complete and config.bandwidth != DEFAULT_BANDWIDTH:
        parts.append(f"ω {config.bandwidth:g} rad/s")
    if not config.saturate:
        parts.append("no saturation")
    return ", ".join(parts) if parts else "ideal"
