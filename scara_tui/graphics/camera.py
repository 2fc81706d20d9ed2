"""The viewer: the seed's camera parameters θ, φ, ρ, D (§2.1-2.2), validated, and presets.

Conventions (what a person expects, not the seed's raw angles):

* ``theta`` (θ, rad) — azimuth of the eye around the world's vertical z axis, measured from +x
  towards +y. Increasing θ orbits the eye counter-clockwise seen from above.
* ``phi`` (φ, rad) — elevation of the eye above the horizontal plane through the target,
  in [-π/2, π/2]: 0 looks horizontally, +π/2 looks straight down (top view).
  The seed's φ is the *polar* angle from the zenith, ``φ_seed = π/2 - phi``.
* ``rho`` (ρ, m) — distance of the eye from the target. Larger ρ moves the eye away.
* ``D`` — the eye-to-screen distance of the seed's perspective formula, made independent of the
  terminal's size: it is measured in units of half the viewport's smaller side, so ``D = 1``
  is a 90° field of view across that side. Larger D zooms in. (The seed's D is in pixels:
  ``D_seed = D · 240`` on its 640 x 480 VGA screen.)
* ``target`` (m) — the point the eye looks at. The seed looks at the world origin; the centre
  of the robot's workspace keeps it in the middle of the view (see :mod:`.framing`).
* ``projection`` — ``"perspective"`` (the seed's) or ``"orthographic"`` (CAD views; the scale
  is that of the perspective view at the target's distance, ``D/ρ``, so switching keeps size).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from scara_tui.core.errors import ScaraError
from scara_tui.core.units import fixed

Projection = Literal["perspective", "orthographic"]
PROJECTIONS: tuple[str, ...] = ("perspective", "orthographic")

#: Limits the interactive controls clamp to (the validator accepts anything positive).
RHO_RANGE = (0.05, 100.0)       # m
D_RANGE = (0.05, 200.0)

#: The default camera frames the bundled robot and workcell (as :func:`~scara_tui.graphics.fit_camera`
#: does at any size); the views fit themselves to the robot and workcell they show.
DEFAULT_TARGET = (0.08, -0.03, 0.28)


class CameraError(ScaraError):
    """A camera parameter is not a usable number; the message names it and its unit."""


@dataclass(frozen=True)
class Camera:
    """A validated viewer position and lens (see the module docstring for conventions).

    Raises
    ------
    CameraError
        If θ, φ, ρ, D or the target are not finite, ρ or D are not positive, φ is outside
        [-90°, 90°] or the projection is unknown.
    """

    theta: float = math.radians(-50.0)
    phi: float = math.radians(35.0)
    rho: float = 2.96
    D: float = 3.7
    projection: Projection = "perspective"
    target: tuple[float, float, float] = DEFAULT_TARGET

    def __post_init__(self) -> None:
        theta = _finite("θ (azimuth)", self.theta)
        phi = _finite("φ (elevation)", self.phi)
        if abs(phi) > math.pi / 2 + 1e-9:
            raise CameraError(f"camera: φ (elevation) must lie within -90°..90°, got {math.degrees(phi):g}°")
        rho = _finite("ρ (eye distance)", self.rho)
        if rho <= 0.0:
            raise CameraError(f"camera: ρ (eye distance) must be greater than 0 mm, got {rho * 1000.0:g} mm")
        d = _finite("D (screen distance)", self.D)
        if d <= 0.0:
            raise CameraError(f"camera: D (screen distance, zoom) must be greater than 0, got {d:g}")
        if self.projection not in PROJECTIONS:
            raise CameraError(f"camera: projection must be one of {', '.join(PROJECTIONS)}, got {self.projection!r}")
        try:
            target = tuple(float(v) for v in self.target)
        except (TypeError, ValueError):
            raise CameraError("camera: target must be three numbers (x, y, z)") from None
        if len(target) != 3 or not all(math.isfinite(v) for v in target):
            raise CameraError("camera: target must be three finite numbers (x, y, z)")
        object.__setattr__(self, "theta", math.remainder(theta, 2 * math.pi))
        object.__setattr__(self, "phi", max(-math.pi / 2, min(math.pi / 2, phi)))
        object.__setattr__(self, "rho", rho)
        object.__setattr__(self, "D", d)
        object.__setattr__(self, "target", target)

    # ------------------------------------------------------------ people
    @classmethod
    def from_human(cls, theta_deg: float | None = None, phi_deg: float | None = None,
                   rho_mm: float | None = None, D: float | None = None,
                   projection: Projection | None = None, base: "Camera | None" = None) -> "Camera":
        """A camera from degrees and millimetres; parameters left ``None`` come from ``base``."""
        cam = base or cls()
        return cam.with_(
            theta=cam.theta if theta_deg is None else math.radians(_num("θ", theta_deg)),
            phi=cam.phi if phi_deg is None else math.radians(_num("φ", phi_deg)),
            rho=cam.rho if rho_mm is None else _num("ρ", rho_mm) / 1000.0,
            D=cam.D if D is None else _num("D", D),
            projection=cam.projection if projection is None else projection,
        )

    def human(self) -> dict[str, float | str]:
        """θ, φ in degrees, ρ in mm, D and the projection, for a status line."""
        return {"theta_deg": math.degrees(self.theta), "phi_deg": math.degrees(self.phi),
                "rho_mm": self.rho * 1000.0, "D": self.D, "projection": self.projection}

    def describe(self) -> str:
        """One line such as ``θ -50.0°  φ 35.0°  ρ 2960 mm  D 3.70  perspective``."""
        return (f"θ {fixed(math.degrees(self.theta))}°  φ {fixed(math.degrees(self.phi))}°  "
                f"ρ {fixed(self.rho * 1000.0, 0)} mm  D {fixed(self.D, 2)}  {self.projection}")

    # ------------------------------------------------------------ moves
    def with_(self, **changes: object) -> "Camera":
        """A copy with ``changes`` applied (validated)."""
        return replace(self, **changes)  # type: ignore[arg-type]

    def orbit(self, dtheta: float) -> "Camera":
        """Turn the eye around the vertical by ``dtheta`` rad."""
        return self.with_(theta=self.theta + float(dtheta))

    def elevate(self, dphi: float) -> "Camera":
        """Raise the eye by ``dphi`` rad, stopping at ±90°."""
        return self.with_(phi=float(np.clip(self.phi + float(dphi), -math.pi / 2, math.pi / 2)))

    def dolly(self, factor: float) -> "Camera":
        """Move the eye away (factor > 1) or closer, within :data:`RHO_RANGE`."""
        return self.with_(rho=float(np.clip(self.rho * _factor(factor), *RHO_RANGE)))

    def zoom(self, factor: float) -> "Camera":
        """Multiply D (factor > 1 zooms in), within :data:`D_RANGE`."""
        return self.with_(D=float(np.clip(self.D * _factor(factor), *D_RANGE)))

    # ------------------------------------------------------------ geometry
    @property
    def eye(self) -> NDArray[np.float64]:
        """The eye's position in world coordinates (m), shape (3,)."""
        cp = math.cos(self.phi)
        back = np.array([cp * math.cos(self.theta), cp * math.sin(self.theta), math.sin(self.phi)])
        return np.asarray(self.target) + self.rho * back

    @cached_property
    def matrix(self) -> NDArray[np.float64]:
        """The world-to-eye matrix A of the seed's eq. (1), shape (4, 4), read-only.

        See :func:`scara_tui.graphics.projection.view_matrix` for its derivation.
        """
        st, ct = math.sin(self.theta), math.cos(self.theta)
        sp, cp = math.sin(self.phi), math.cos(self.phi)
        rot = np.array([
            [-st, ct, 0.0],
            [sp * ct, sp * st, -cp],
            [-cp * ct, -cp * st, -sp],
        ])
        out = np.eye(4)
        out[:3, :3] = rot
        out[:3, 3] = -rot @ self.eye
        out.flags.writeable = False
        return out


#: The classic four views of CAD. Orthographic ones keep the world's z up on the screen
#: (top view: x right, y up).
PRESETS: dict[str, dict[str, object]] = {
    "persp": {"theta": math.radians(-50.0), "phi": math.radians(35.0), "projection": "perspective"},
    "top": {"theta": math.radians(-90.0), "phi": math.radians(90.0), "projection": "orthographic"},
    "front": {"theta": math.radians(-90.0), "phi": 0.0, "projection": "orthographic"},
    "side": {"theta": 0.0, "phi": 0.0, "projection": "orthographic"},
}


def preset(name: str, base: Camera | None = None) -> Camera:
    """One of :data:`PRESETS` ("persp", "top", "front", "side"), keeping ``base``'s ρ, D, target.

    The views fit the result to the workspace (:func:`~scara_tui.graphics.fit_camera`).
    """
    if name not in PRESETS:
        raise CameraError(f"camera: unknown view {name!r}; choose one of {', '.join(PRESETS)}")
    return (base or Camera()).with_(**PRESETS[name])


def _finite(label: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise CameraError(f"camera: {label} must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise CameraError(f"camera: {label} must be a finite number, got {v}")
    return v


def _num(label: str, value: object) -> float:
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise CameraError(f"camera: {label} must be a number, got {value!r}") from None


def _factor(factor: float) -> float:
    f = float(factor)
    if not math.isfinite(f) or f <= 0.0:
        raise CameraError(f"camera: a zoom or dolly factor must be a positive number, got {factor!r}")
    return f
