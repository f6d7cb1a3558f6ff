"""Sensor section of the configuration: what a real camera adds to the renderer (``sensor.*``).

``sensor.profile`` picks a documented set of numbers (:class:`SensorProfile`: ``ideal`` = the
renderer's clean frames, ``indoor``, ``dim``); every other key overrides one number of the
profile when given (None = the profile's). :meth:`SensorConfig.resolve` gives the numbers the
simulator applies (:class:`SensorEffects`). Lens distortion is the camera's (``camera.k1``,
``camera.k2``: :mod:`taunav.config.camera`), since perception must know it like a calibration.

The simulator applies the effects in the order a camera produces them (docs/sensor.md):
scene radiance (shading, :mod:`taunav.sim.renderer`) -> lens (distortion, vignetting, motion
blur) -> sensor (exposure gain, noise) -> gamma encoding and quantisation to uint8
(:mod:`taunav.sim.sensor`).

``sensor.gyro_noise_radps`` and ``sensor.gyro_bias_radps`` are the robot's gyro (the yaw rate
that ``perception.derotation = imu`` removes from the flow): a MEMS gyro of the class a
Jackal carries, the same in every profile, since the profiles describe the camera (numbers and
reasons: :data:`JACKAL_GYRO_NOISE_RADPS`, :data:`JACKAL_GYRO_BIAS_RADPS`, docs/perception.md
"Derotation").

``sensor.faults`` lists camera faults in time (:class:`SensorFault`, DESIGN.md section 9):
blackout, freeze, exposure_step, occlude_left, occlude_right and drop_burst, each from ``at_s``
for ``duration_s`` seconds of simulated time; the simulator applies them frame by frame
(:mod:`taunav.sim.faults`, docs/sensor.md "Faults").
"""

from __future__ import annotations

import dataclasses
from enum import Enum
from typing import Annotated, Any, Final

from pydantic import BeforeValidator, Field

from taunav.config.section import config_section
from taunav.errors import ConfigError, did_you_mean

__all__ = [
    "JACKAL_GYRO_BIAS_RADPS",
    "JACKAL_GYRO_NOISE_RADPS",
    "FaultKind",
    "SensorConfig",
    "SensorEffects",
    "SensorFault",
    "SensorProfile",
    "check_faults",
    "check_shading",
]

#: Most renders averaged over one exposure.
_MAX_BLUR_SAMPLES: Final = 64

#: Standard deviation of one gyro reading (the mean yaw rate over a frame period), rad/s. A
#: Jackal's MEMS gyros (its built-in IMU; a UM7 or MicroStrain 3DM-GX5 add-on) have a white
#: noise density of about 0.005-0.01 deg/s/sqrt(Hz): 0.0005-0.001 rad/s over the 30 Hz band of
#: a 60 Hz reading. On a skid-steer base the vibration of the wheels' scrubbing adds several
#: times that; 0.005 rad/s (0.29 deg/s) is the reading's spread on a moving robot.
JACKAL_GYRO_NOISE_RADPS: Final = 0.005
#: Constant offset of every gyro reading, rad/s. A MEMS gyro is zeroed at start-up, and its
#: zero-rate output then drifts with temperature by tenths of a degree per second (the
#: MPU-9250's +-0.24 deg/s over its range; a GX5's turn-on repeatability 0.04 deg/s):
#: 0.003 rad/s (0.17 deg/s) is the residual bias of an ordinary run.
JACKAL_GYRO_BIAS_RADPS: Final = 0.003


class SensorProfile(Enum):
    """Named sets of sensor numbers (docs/sensor.md lists them)."""

    #: Every effect off: the renderer's frames as they are, bit for bit.
    IDEAL = "ideal"
    #: An ordinary camera in a lit room: noise 5, jitter 0.08, 1/120 s, 3 % drops, shading 0.5,
    #: vignetting 0.25.
    INDOOR = "indoor"
    #: A dim room: noise 9, jitter 0.12, 1/60 s, 5 % drops, stronger shading and vignetting.
    DIM = "dim"


class FaultKind(Enum):
    """What goes wrong with the camera during a :class:`SensorFault` (docs/sensor.md)."""

    #: Every frame is black: the scene's light is zero (the sensor's noise still applies).
    BLACKOUT = "blackout"
    #: The last delivered frame is delivered again, bit for bit, with new stamps (a stuck driver).
    FREEZE = "freeze"
    #: The exposure gain steps by ``gain`` (auto exposure gone wrong: saturated or dark frames).
    EXPOSURE_STEP = "exposure_step"
    #: The left half of the image is covered by something flat and dark (a hand, a lens cap).
    OCCLUDE_LEFT = "occlude_left"
    #: The right half of the image is covered.
    OCCLUDE_RIGHT = "occlude_right"
    #: No frame is delivered at all (the environment flags each one dropped).
    DROP_BURST = "drop_burst"


def _fault_kind(kind: object) -> object:
    """A fault's kind from its name (any case), with a "did you mean" for a misspelt one."""
    if isinstance(kind, FaultKind):
        return kind
    found = next((k for k in FaultKind if str(kind).lower() == k.value), None)
    if found is None:
        names = [k.value for k in FaultKind]
        msg = f"kind: expected one of {', '.join(names)}, got {kind!r}{did_you_mean(kind, names)}"
        raise ConfigError(msg)
    return found


#: A number >= 0 (noise, jitter, times, distances).
NonNegative = Annotated[float, Field(ge=0.0)]
#: A number > 0.
Positive = Annotated[float, Field(gt=0.0)]
#: A probability or fraction of light lost, in [0, 1).
Fraction = Annotated[float, Field(ge=0.0, lt=1.0)]
#: The strength of the camera-borne light, in [0, 1].
Strength = Annotated[float, Field(ge=0.0, le=1.0)]
#: Renders averaged over one exposure.
BlurSamples = Annotated[int, Field(ge=2, le=_MAX_BLUR_SAMPLES)]
#: Encoding gamma.
Gamma = Annotated[float, Field(ge=1.0, le=4.0)]


@config_section(prefix="", kw_only=True)
class SensorFault:
    """One camera fault: ``kind`` from ``at_s`` for ``duration_s`` seconds of simulated time.

    A frame with stamp t is affected when ``at_s <= t < at_s + duration_s``. Errors name the
    field (``duration_s: expected ...``); from a configuration file or ``--set`` they name the
    whole key path (``sensor.faults[2].duration_s: ...``).
    """

    kind: Annotated[FaultKind, BeforeValidator(_fault_kind)]
    """What goes wrong (:class:`FaultKind`; a name is accepted, e.g. ``"blackout"``)."""
    at_s: NonNegative
    """Start, seconds of simulated time since the episode's reset."""
    duration_s: Positive
    """Length, seconds."""
    gain: Positive | None = None
    """Exposure gain during an ``exposure_step`` (2.5 = two and a half times the light, bright
    surfaces saturate; 0.2 = dark frames); None for every other kind."""

    def __post_init__(self) -> None:
        if self.kind is FaultKind.EXPOSURE_STEP:
            if self.gain is None:
                msg = "gain: an exposure_step needs a gain > 0 (e.g. 2.5), got none"
                raise ConfigError(msg)
        elif self.gain is not None:
            msg = (
                f"gain: only an exposure_step takes a gain, got {self.gain!r} for {self.kind.value}"
            )
            raise ConfigError(msg)

    @property
    def end_s(self) -> float:
        """When the fault ends (the first stamp no longer affected), seconds."""
        return self.at_s + self.duration_s


def check_faults(faults: object) -> tuple[SensorFault, ...]:
    """``sensor.faults`` as a tuple of :class:`SensorFault` (a list is accepted).

    Raises:
        ConfigError: Naming ``sensor.faults`` or the element that is not a SensorFault.
    """
    if not isinstance(faults, list | tuple):
        msg = f"sensor.faults: expected a list of faults, got {type(faults).__name__}"
        raise ConfigError(msg)
    for index, fault in enumerate(faults):
        if not isinstance(fault, SensorFault):
            msg = f"sensor.faults[{index}]: expected a SensorFault, got {type(fault).__name__}"
            raise ConfigError(msg)
    return tuple(faults)


@config_section(prefix="sensor", kw_only=True)
class SensorEffects:
    """The resolved sensor numbers the simulator applies (:meth:`SensorConfig.resolve`).

    The defaults switch every effect on the frames off (the gyro is a Jackal's). Gains and noise
    act on the renderer's gray levels as they are; ``gamma`` > 1 treats them as linear light and
    encodes the result last.
    """

    noise_std_gray: NonNegative = 0.0
    """Standard deviation of additive Gaussian pixel noise, gray levels (0-255, before gamma), >=
    0."""
    gain_jitter: NonNegative = 0.0
    """Standard deviation of the log of the per-frame exposure gain: each frame is multiplied
    by exp(N(0, gain_jitter^2)), e.g. 0.05 for about +-5 %."""
    exposure_s: NonNegative = 0.0
    """Exposure time over which motion blurs the image, s; 0 = no blur. At most one frame
    period (the environment checks)."""
    blur_samples: BlurSamples = 3
    """Renders averaged over the exposure when exposure_s > 0."""
    drop_probability: Fraction = 0.0
    """Probability that a frame is dropped."""
    shading: Strength = 0.0
    """Strength of the light carried at the camera: a surface's radiance is scaled by (1
    - shading) + shading * cos(incidence) / falloff (docs/sensor.md); 0 = flat (off)."""
    shading_falloff_m: NonNegative = 0.0
    """Distance at which the camera-borne light halves, metres: falloff = 1 + distance /
    shading_falloff_m; 0 = no falloff."""
    vignetting: Fraction = 0.0
    """Fraction of the light lost in the image corners: a cos^4-shaped radial gain, 1 at
    the principal point and 1 - vignetting in the farthest corner."""
    gamma: Gamma = 1.0
    """Encoding gamma: out = 255 (v / 255)^(1 / gamma); 1 = linear (off), 2.2 = the
    usual camera encoding."""
    faults: Annotated[tuple[SensorFault, ...], BeforeValidator(check_faults)] = ()
    """Camera faults in time (:class:`SensorFault`), applied frame by frame by the simulator
    (:mod:`taunav.sim.faults`); none by default."""
    gyro_noise_radps: NonNegative = JACKAL_GYRO_NOISE_RADPS
    """Standard deviation of the gyro's Gaussian noise on each reading (the mean yaw rate over a
    frame period), rad/s; 0 = none. Not a frame effect: the default is a Jackal's gyro
    (:data:`JACKAL_GYRO_NOISE_RADPS`)."""
    gyro_bias_radps: float = JACKAL_GYRO_BIAS_RADPS
    """Constant offset of every gyro reading, rad/s, finite (either sign); 0 = none. Default
    :data:`JACKAL_GYRO_BIAS_RADPS`."""

    @property
    def enabled(self) -> bool:
        """Whether any effect after the render (all but shading) changes the frames."""
        return (
            self.noise_std_gray > 0.0
            or self.gain_jitter > 0.0
            or self.exposure_s > 0.0
            or self.drop_probability > 0.0
            or self.vignetting > 0.0
            or self.gamma != 1.0
        )

    @property
    def blurs(self) -> bool:
        """Whether frames are averaged over the exposure."""
        return self.exposure_s > 0.0

    @property
    def ideal(self) -> bool:
        """Whether nothing at all changes the renderer's frames (shading and faults included)."""
        return not self.enabled and self.shading == 0.0 and not self.faults


def check_shading(shading: object, shading_falloff_m: object) -> tuple[float, float]:
    """Validated (shading, shading_falloff_m) (the renderer's options use this too).

    Raises:
        ConfigError: Naming ``sensor.shading`` or ``sensor.shading_falloff_m``.
    """
    given: dict[str, Any] = {"shading": shading, "shading_falloff_m": shading_falloff_m}
    effects = SensorEffects(**given)
    return effects.shading, effects.shading_falloff_m


#: The numbers of each profile (docs/sensor.md explains the choices).
_PROFILES: Final[dict[SensorProfile, SensorEffects]] = {
    SensorProfile.IDEAL: SensorEffects(),
    SensorProfile.INDOOR: SensorEffects(
        noise_std_gray=5.0,
        gain_jitter=0.08,
        exposure_s=1.0 / 120.0,
        blur_samples=3,
        drop_probability=0.03,
        shading=0.5,
        shading_falloff_m=10.0,
        vignetting=0.25,
    ),
    SensorProfile.DIM: SensorEffects(
        noise_std_gray=9.0,
        gain_jitter=0.12,
        exposure_s=1.0 / 60.0,
        blur_samples=3,
        drop_probability=0.05,
        shading=0.7,
        shading_falloff_m=6.0,
        vignetting=0.4,
    ),
}


@config_section(prefix="sensor", kw_only=True)
class SensorConfig:
    """Camera sensor realism: a profile and per-number overrides (default: ``ideal``, all off).

    Every key but ``profile`` is None by default, meaning the profile's number; a value given
    replaces it (``sensor: {profile: indoor, noise_std_gray: 2}``). The numbers are checked when
    the section is made; :meth:`resolve` returns them. Lens distortion is ``camera.k1``,
    ``camera.k2``.
    """

    profile: SensorProfile = SensorProfile.IDEAL
    """Named numbers: ``ideal`` (everything off, the renderer's frames bit for bit), ``indoor`` (an
    ordinary camera in a lit room) or ``dim`` (a dim room: longer exposure, more gain, more noise);
    docs/sensor.md lists them."""
    noise_std_gray: NonNegative | None = None
    """Gaussian pixel noise, standard deviation in gray levels (0-255, before gamma).
    Profiles: ideal 0, indoor 5, dim 9."""
    gain_jitter: NonNegative | None = None
    """Standard deviation of the log of the per-frame exposure gain (auto exposure flicker).
    Profiles: 0, 0.08, 0.12."""
    exposure_s: NonNegative | None = None
    """Exposure time, s, over which motion blurs the frame, at most one frame period (1 /
    camera.rate_hz); 0 = no blur. Profiles: 0, 1/120, 1/60."""
    blur_samples: BlurSamples | None = None
    """Renders averaged over the exposure. Profiles: 3."""
    drop_probability: Fraction | None = None
    """Probability that a frame is dropped (the last one is repeated and flagged).
    Profiles: 0, 0.03, 0.05."""
    shading: Strength | None = None
    """Strength of a light at the camera: surfaces seen at a grazing angle or far away
    are darker, radiance times (1 - shading) + shading * cos(incidence) / (1 + distance /
    shading_falloff_m); 0 = flat. Profiles: 0, 0.5, 0.7."""
    shading_falloff_m: NonNegative | None = None
    """Distance at which that light halves, metres; 0 = no falloff. Profiles: 0, 10, 6."""
    vignetting: Fraction | None = None
    """Fraction of light lost in the image's farthest corner, with a cos^4-shaped fall
    from the principal point. Profiles: 0, 0.25, 0.4."""
    gamma: Gamma | None = None
    """Encoding gamma, for worlds whose gray levels are linear light: out = 255 (v /
    255)^(1 / gamma); 1 = off. The bundled worlds' gray levels are already what a camera delivers,
    so every profile keeps 1 (docs/sensor.md)."""
    faults: Annotated[tuple[SensorFault, ...], BeforeValidator(check_faults)] = ()
    """Camera faults in time, a list of mappings with ``kind`` (blackout, freeze, exposure_step,
    occlude_left, occlude_right, drop_burst), ``at_s`` (>= 0), ``duration_s`` (> 0) and, for
    exposure_step only, ``gain`` (> 0); e.g. ``[{kind: blackout, at_s: 8.0, duration_s: 1.0}]``.
    Default none; no profile has any (docs/sensor.md "Faults")."""
    gyro_noise_radps: NonNegative = JACKAL_GYRO_NOISE_RADPS
    """The robot's gyro: standard deviation of the Gaussian noise of each reading (the mean yaw
    rate over a frame period), rad/s. Default 0.005, a Jackal's MEMS gyro on a moving
    skid-steer base, in every profile (the profiles are the camera's); 0 = a perfect gyro. Read by
    ``perception.derotation = imu``."""
    gyro_bias_radps: float = JACKAL_GYRO_BIAS_RADPS
    """The gyro's constant offset, rad/s, finite, either sign. Default 0.003, the residual bias of
    a MEMS gyro zeroed at start-up; 0 = none."""

    def resolve(self) -> SensorEffects:
        """The profile's numbers with the given overrides.

        Raises:
            ConfigError: Naming the key, for a value out of its range.
        """
        base = _PROFILES[self.profile]
        overrides = {
            f.name: getattr(self, f.name)
            for f in dataclasses.fields(self)
            if f.name not in ("profile", "faults") and getattr(self, f.name) is not None
        }  # the gyro's numbers are not the profile's: always given
        if self.faults:
            overrides["faults"] = self.faults
        return dataclasses.replace(base, **overrides) if overrides else base

    @property
    def enabled(self) -> bool:
        """Whether any effect after the render changes the frames (``SensorEffects.enabled``)."""
        return self.resolve().enabled

    @property
    def blurs(self) -> bool:
        """Whether frames are averaged over the exposure."""
        return self.resolve().blurs
