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
import math
from dataclasses import dataclass
from enum import Enum
from typing import Final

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
    "check_gyro",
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


def _number(
    name: str, value: object, *, low: float, high: float = math.inf, open_high: bool = False
) -> float:
    """The value as a float in [low, high] ([low, high) if open_high), else a ConfigError."""
    number = math.nan
    if not isinstance(value, bool) and isinstance(value, int | float):
        number = float(value)
    inside = (
        math.isfinite(number) and low <= number and (number < high if open_high else number <= high)
    )
    if not inside:
        bound = ")" if open_high else "]"
        where = f">= {low:g}" if high == math.inf else f"in [{low:g}, {high:g}{bound}"
        msg = f"sensor.{name}: expected a finite number {where}, got {value!r}"
        raise ConfigError(msg)
    return number


def check_shading(shading: object, shading_falloff_m: object) -> tuple[float, float]:
    """Validated (shading, shading_falloff_m) (the renderer's options use this too).

    Raises:
        ConfigError: Naming ``sensor.shading`` or ``sensor.shading_falloff_m``.
    """
    return (
        _number("shading", shading, low=0.0, high=1.0),
        _number("shading_falloff_m", shading_falloff_m, low=0.0),
    )


def check_gyro(noise_radps: object, bias_radps: object) -> tuple[float, float]:
    """Validated (gyro_noise_radps, gyro_bias_radps).

    Raises:
        ConfigError: Naming ``sensor.gyro_noise_radps`` (a finite number >= 0) or
            ``sensor.gyro_bias_radps`` (a finite number).
    """
    bias = math.nan
    if not isinstance(bias_radps, bool) and isinstance(bias_radps, int | float):
        bias = float(bias_radps)
    if not math.isfinite(bias):
        msg = f"sensor.gyro_bias_radps: expected a finite number (rad/s), got {bias_radps!r}"
        raise ConfigError(msg)
    return _number("gyro_noise_radps", noise_radps, low=0.0), bias


def _fault_number(name: str, value: object, *, positive: bool) -> float:
    """A fault's time or gain as a float (> 0 if positive, else >= 0), else a ConfigError.

    The message names the field only (``duration_s: ...``); the configuration loader puts the
    fault's key path in front (``sensor.faults[2].duration_s: ...``).
    """
    number = math.nan
    if not isinstance(value, bool) and isinstance(value, int | float):
        number = float(value)
    if not (math.isfinite(number) and (number > 0.0 if positive else number >= 0.0)):
        bound = "> 0" if positive else ">= 0"
        msg = f"{name}: expected a finite number {bound}, got {value!r}"
        raise ConfigError(msg)
    return number


@dataclass(frozen=True, kw_only=True)
class SensorFault:
    """One camera fault: ``kind`` from ``at_s`` for ``duration_s`` seconds of simulated time.

    A frame with stamp t is affected when ``at_s <= t < at_s + duration_s``. Errors name the
    field (``duration_s: expected ...``); from a configuration file or ``--set`` they name the
    whole key path (``sensor.faults[2].duration_s: ...``).

    Attributes:
        kind: What goes wrong (:class:`FaultKind`; a name is accepted, e.g. ``"blackout"``).
        at_s: Start, seconds of simulated time since the episode's reset, >= 0.
        duration_s: Length, seconds, > 0.
        gain: Exposure gain during an ``exposure_step``, > 0 (2.5 = two and a half times the
            light, bright surfaces saturate; 0.2 = dark frames); None for every other kind.
    """

    kind: FaultKind
    at_s: float
    duration_s: float
    gain: float | None = None

    def __post_init__(self) -> None:
        kind: object = self.kind
        if not isinstance(kind, FaultKind):
            names = [k.value for k in FaultKind]
            found = next((k for k in FaultKind if str(kind).lower() == k.value), None)
            if found is None:
                msg = (
                    f"kind: expected one of {', '.join(names)}, got {kind!r}"
                    f"{did_you_mean(kind, names)}"
                )
                raise ConfigError(msg)
            object.__setattr__(self, "kind", found)
        object.__setattr__(self, "at_s", _fault_number("at_s", self.at_s, positive=False))
        duration = _fault_number("duration_s", self.duration_s, positive=True)
        object.__setattr__(self, "duration_s", duration)
        if self.kind is FaultKind.EXPOSURE_STEP:
            if self.gain is None:
                msg = "gain: an exposure_step needs a gain > 0 (e.g. 2.5), got none"
                raise ConfigError(msg)
            object.__setattr__(self, "gain", _fault_number("gain", self.gain, positive=True))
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


@dataclass(frozen=True, kw_only=True)
class SensorEffects:
    """The resolved sensor numbers the simulator applies (:meth:`SensorConfig.resolve`).

    The defaults switch every effect on the frames off (the gyro is a Jackal's). Gains and noise
    act on the renderer's gray levels as they are; ``gamma`` > 1 treats them as linear light and
    encodes the result last.

    Attributes:
        noise_std_gray: Standard deviation of additive Gaussian pixel noise, gray levels (0-255,
            before gamma), >= 0.
        gain_jitter: Standard deviation of the log of the per-frame exposure gain, >= 0: each
            frame is multiplied by exp(N(0, gain_jitter^2)), e.g. 0.05 for about +-5 %.
        exposure_s: Exposure time over which motion blurs the image, s, >= 0; 0 = no blur. At
            most one frame period (the environment checks).
        blur_samples: Renders averaged over the exposure when exposure_s > 0, 2-64.
        drop_probability: Probability that a frame is dropped, in [0, 1).
        shading: Strength of the light carried at the camera, in [0, 1]: a surface's
            radiance is scaled by (1 - shading) + shading * cos(incidence) / falloff
            (docs/sensor.md); 0 = flat (off).
        shading_falloff_m: Distance at which the camera-borne light halves, metres, >= 0:
            falloff = 1 + distance / shading_falloff_m; 0 = no falloff.
        vignetting: Fraction of the light lost in the image corners, in [0, 1): a cos^4-shaped
            radial gain, 1 at the principal point and 1 - vignetting in the farthest corner.
        gamma: Encoding gamma, in [1, 4]: out = 255 (v / 255)^(1 / gamma); 1 = linear (off),
            2.2 = the usual camera encoding.
        faults: Camera faults in time (:class:`SensorFault`), applied frame by frame by the
            simulator (:mod:`taunav.sim.faults`); none by default.
        gyro_noise_radps: Standard deviation of the gyro's Gaussian noise on each reading (the
            mean yaw rate over a frame period), rad/s, >= 0; 0 = none. Not a frame effect:
            the default is a Jackal's gyro (:data:`JACKAL_GYRO_NOISE_RADPS`).
        gyro_bias_radps: Constant offset of every gyro reading, rad/s, finite (either sign);
            0 = none. Default :data:`JACKAL_GYRO_BIAS_RADPS`.
    """

    noise_std_gray: float = 0.0
    gain_jitter: float = 0.0
    exposure_s: float = 0.0
    blur_samples: int = 3
    drop_probability: float = 0.0
    shading: float = 0.0
    shading_falloff_m: float = 0.0
    vignetting: float = 0.0
    gamma: float = 1.0
    faults: tuple[SensorFault, ...] = ()
    gyro_noise_radps: float = JACKAL_GYRO_NOISE_RADPS
    gyro_bias_radps: float = JACKAL_GYRO_BIAS_RADPS

    def __post_init__(self) -> None:
        object.__setattr__(self, "faults", check_faults(self.faults))
        noise, bias = check_gyro(self.gyro_noise_radps, self.gyro_bias_radps)
        object.__setattr__(self, "gyro_noise_radps", noise)
        object.__setattr__(self, "gyro_bias_radps", bias)
        for name in ("noise_std_gray", "gain_jitter", "exposure_s"):
            object.__setattr__(self, name, _number(name, getattr(self, name), low=0.0))
        samples: object = self.blur_samples
        if (
            isinstance(samples, bool)
            or not isinstance(samples, int)
            or not 2 <= samples <= _MAX_BLUR_SAMPLES
        ):
            msg = (
                f"sensor.blur_samples: expected an integer in [2, {_MAX_BLUR_SAMPLES}], "
                f"got {samples!r}"
            )
            raise ConfigError(msg)
        drop = _number("drop_probability", self.drop_probability, low=0.0, high=1.0, open_high=True)
        object.__setattr__(self, "drop_probability", drop)
        shading, falloff = check_shading(self.shading, self.shading_falloff_m)
        object.__setattr__(self, "shading", shading)
        object.__setattr__(self, "shading_falloff_m", falloff)
        vignetting = _number("vignetting", self.vignetting, low=0.0, high=1.0, open_high=True)
        object.__setattr__(self, "vignetting", vignetting)
        object.__setattr__(self, "gamma", _number("gamma", self.gamma, low=1.0, high=4.0))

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


@dataclass(frozen=True, kw_only=True)
class SensorConfig:
    """Camera sensor realism: a profile and per-number overrides (default: ``ideal``, all off).

    Every key but ``profile`` is None by default, meaning the profile's number; a value given
    replaces it (``sensor: {profile: indoor, noise_std_gray: 2}``). The numbers are checked when
    the section is made; :meth:`resolve` returns them. Lens distortion is ``camera.k1``,
    ``camera.k2``.

    Attributes:
        profile: Named numbers: ``ideal`` (everything off, the renderer's frames bit for bit),
            ``indoor`` (an ordinary camera in a lit room) or ``dim`` (a dim room: longer
            exposure, more gain, more noise); docs/sensor.md lists them.
        noise_std_gray: Gaussian pixel noise, standard deviation in gray levels (0-255, before
            gamma), >= 0. Profiles: ideal 0, indoor 5, dim 9.
        gain_jitter: Standard deviation of the log of the per-frame exposure gain (auto
            exposure flicker), >= 0. Profiles: 0, 0.08, 0.12.
        exposure_s: Exposure time, s, over which motion blurs the frame, >= 0 and at most one
            frame period (1 / camera.rate_hz); 0 = no blur. Profiles: 0, 1/120, 1/60.
        blur_samples: Renders averaged over the exposure, integer 2-64. Profiles: 3.
        drop_probability: Probability that a frame is dropped (the last one is repeated and
            flagged), in [0, 1). Profiles: 0, 0.03, 0.05.
        shading: Strength of a light at the camera, in [0, 1]: surfaces seen at a grazing angle
            or far away are darker, radiance times (1 - shading) + shading * cos(incidence) /
            (1 + distance / shading_falloff_m); 0 = flat. Profiles: 0, 0.5, 0.7.
        shading_falloff_m: Distance at which that light halves, metres, >= 0; 0 = no falloff.
            Profiles: 0, 10, 6.
        vignetting: Fraction of light lost in the image's farthest corner, in [0, 1), with a
            cos^4-shaped fall from the principal point. Profiles: 0, 0.25, 0.4.
        gamma: Encoding gamma, in [1, 4], for worlds whose gray levels are linear light: out =
            255 (v / 255)^(1 / gamma); 1 = off. The bundled worlds' gray levels are already
            what a camera delivers, so every profile keeps 1 (docs/sensor.md).
        faults: Camera faults in time, a list of mappings with ``kind`` (blackout, freeze,
            exposure_step, occlude_left, occlude_right, drop_burst), ``at_s`` (>= 0),
            ``duration_s`` (> 0) and, for exposure_step only, ``gain`` (> 0); e.g.
            ``[{kind: blackout, at_s: 8.0, duration_s: 1.0}]``. Default none; no profile has
            any (docs/sensor.md "Faults").
        gyro_noise_radps: The robot's gyro: standard deviation of the Gaussian noise of each
            reading (the mean yaw rate over a frame period), rad/s, >= 0. Default 0.005, a
            Jackal's MEMS gyro on a moving skid-steer base, in every profile (the profiles are
            the camera's); 0 = a perfect gyro. Read by ``perception.derotation = imu``.
        gyro_bias_radps: The gyro's constant offset, rad/s, finite, either sign. Default
            0.003, the residual bias of a MEMS gyro zeroed at start-up; 0 = none.
    """

    profile: SensorProfile = SensorProfile.IDEAL
    noise_std_gray: float | None = None
    gain_jitter: float | None = None
    exposure_s: float | None = None
    blur_samples: int | None = None
    drop_probability: float | None = None
    shading: float | None = None
    shading_falloff_m: float | None = None
    vignetting: float | None = None
    gamma: float | None = None
    faults: tuple[SensorFault, ...] = ()
    gyro_noise_radps: float = JACKAL_GYRO_NOISE_RADPS
    gyro_bias_radps: float = JACKAL_GYRO_BIAS_RADPS

    def __post_init__(self) -> None:
        object.__setattr__(self, "faults", check_faults(self.faults))
        profile: object = self.profile
        if not isinstance(profile, SensorProfile):
            names = ", ".join(p.value for p in SensorProfile)
            msg = f"sensor.profile: expected one of {names}, got {profile!r}"
            raise ConfigError(msg)
        self.resolve()  # the numbers are checked once, where they are resolved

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
