"""Camera lens and sensor effects after the render: vignetting, motion blur, gain, noise, gamma.

The numbers come from the ``sensor`` section (:class:`~taunav.config.sensor.SensorConfig`, a
profile and overrides, re-exported here; :meth:`~taunav.config.sensor.SensorConfig.resolve`
gives the :class:`~taunav.config.sensor.SensorEffects` applied). All effects are off by default
(the renderer's image passes through unchanged, bit for bit). Shading and lens distortion happen
in the renderer, which knows the geometry (:mod:`taunav.sim.renderer`).

The order is a camera's (docs/sensor.md). The renderer's frame is the scene's radiance (shading
included) through the lens (distortion). The exposure integrates the scene while the robot
moves (motion blur: the mean of renders at poses spread over the exposure) and the lens dims the
image towards its corners (vignetting: a fixed per-pixel gain, :func:`vignetting_gain`). The
auto-exposure gain varies from frame to frame (exposure jitter: one multiplicative gain per
frame), the sensor adds noise (Gaussian, in gray levels), and the result is gamma-encoded (when
``gamma`` > 1, which treats the render as linear light; the profiles keep 1) and quantised to
uint8 (:func:`apply_sensor_effects`). A dropped frame never reaches the
consumer; the environment then repeats the last delivered frame and flags it (see
`taunav.sim.env`).

The robot's gyro (:class:`Gyro`: ``sensor.gyro_noise_radps``, ``sensor.gyro_bias_radps``) reads
the mean yaw rate over each frame period plus a constant bias and Gaussian noise; its draws
come from a Generator of its own, so a gyro changes no camera frame.

Every random draw comes from a `numpy.random.Generator` the caller passes (the environment uses a
child of the episode's Generator), in a fixed order per frame, so a seed fixes the result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Final

import numpy as np
import numpy.typing as npt

from taunav.config.sensor import SensorConfig, SensorEffects, SensorProfile
from taunav.errors import InputError

if TYPE_CHECKING:
    from collections.abc import Sequence

    from taunav.sim.camera import CameraConfig

__all__ = [
    "FrameEffects",
    "Gyro",
    "Sensor",
    "SensorConfig",
    "SensorEffects",
    "SensorProfile",
    "apply_sensor_effects",
    "average_exposure",
    "draw_frame_effects",
    "gamma_table",
    "resolve_sensor",
    "vignetting_gain",
]

UInt8Image = npt.NDArray[np.uint8]
Float32Array = npt.NDArray[np.float32]

#: Steps per gray level of the gamma table (its input is quantised to 1/16 gray level).
_GAMMA_STEPS: Final = 16
#: Most renders one exposure averages (their sum must fit in uint16).
_MAX_AVERAGED: Final = 257


def resolve_sensor(config: SensorConfig | SensorEffects | None) -> SensorEffects:
    """The effects of a ``sensor`` section (or the effects themselves; None = all off).

    Raises:
        InputError: For anything else.
    """
    given: object = config
    if given is None:
        return SensorEffects()
    if isinstance(given, SensorEffects):
        return given
    if isinstance(given, SensorConfig):
        return given.resolve()
    msg = f"sensor: expected a SensorConfig or SensorEffects, got {type(given).__name__}"
    raise InputError(msg)


@dataclass(frozen=True)
class FrameEffects:
    """The random draws of one frame.

    Attributes:
        dropped: The frame never reaches the consumer.
        gain: Multiplicative exposure gain, > 0 (1 = none).
        noise_seed: Seed of the frame's pixel noise, or None for no noise.
    """

    dropped: bool = False
    gain: float = 1.0
    noise_seed: int | None = None


def draw_frame_effects(
    rng: np.random.Generator,
    *,
    config: SensorConfig | SensorEffects,
    can_drop: bool = True,
) -> FrameEffects:
    """Draw the random effects of one frame from `rng`, always in the same order.

    Args:
        rng: The episode's sensor Generator; advanced by this call.
        config: Sensor effects (or the section they resolve from).
        can_drop: False for the first frame of an episode, which has nothing to repeat.

    Returns:
        The draws for one frame.
    """
    effects = resolve_sensor(config)
    dropped = False
    if effects.drop_probability > 0.0:
        # Drawn even when dropping is impossible, so the first frame shifts nothing that follows.
        dropped = bool(rng.random() < effects.drop_probability) and can_drop
    gain = 1.0
    if effects.gain_jitter > 0.0:
        gain = math.exp(float(rng.normal(0.0, effects.gain_jitter)))
    noise_seed = None
    if effects.noise_std_gray > 0.0:
        noise_seed = int(rng.integers(0, 2**63 - 1))
    return FrameEffects(dropped=dropped, gain=gain, noise_seed=noise_seed)


def _check_image(name: str, image: npt.ArrayLike) -> UInt8Image:
    array = np.asarray(image)
    if array.dtype != np.uint8 or array.ndim != 2 or array.size == 0:
        msg = (
            f"{name}: expected a non-empty uint8 array of shape (H, W), "
            f"got {array.dtype} {array.shape}"
        )
        raise InputError(msg)
    return array


def average_exposure(renders: Sequence[UInt8Image]) -> Float32Array:
    """Mean of renders taken at poses spread over the exposure: the motion-blurred image.

    Args:
        renders: Shape (H, W) uint8 frames, all of one shape (at most 257: summed in uint16).

    Returns:
        Shape (H, W), float32 gray levels in [0, 255].

    Raises:
        InputError: If there is no render, too many, or the shapes or dtypes differ.
    """
    if not 0 < len(renders) <= _MAX_AVERAGED:
        msg = f"average_exposure: expected 1 to {_MAX_AVERAGED} renders, got {len(renders)}"
        raise InputError(msg)
    first = _check_image("average_exposure: renders[0]", renders[0])
    total = first.astype(np.uint16)
    for index, render in enumerate(renders[1:], start=1):
        image = _check_image(f"average_exposure: renders[{index}]", render)
        if image.shape != first.shape:
            msg = f"average_exposure: renders[{index}] has shape {image.shape}, not {first.shape}"
            raise InputError(msg)
        np.add(total, image, out=total)
    mean = total.astype(np.float32)
    mean *= np.float32(1.0 / len(renders))
    return mean


def vignetting_gain(camera: CameraConfig, vignetting: float) -> Float32Array:
    """The lens's per-pixel gain: cos^4-shaped, 1 at the principal point, 1 - v in the corner.

    With rho the pixel's normalised radius ((col - cx) / fx, (row - cy) / fy) on the sensor,
    c = cos^4(atan(rho)) = 1 / (1 + rho^2)^2 is the natural falloff of a pinhole lens; the gain
    is ``1 - vignetting * (1 - c) / (1 - c_corner)``, c_corner that of the corner pixel centre
    farthest from the principal point, so that pixel gets exactly ``1 - vignetting``.

    Args:
        camera: The camera (size and intrinsics).
        vignetting: Fraction of light lost in the farthest corner, in [0, 1).

    Returns:
        Shape (height_px, width_px), float32, in [1 - vignetting, 1]; all ones for 0.
    """
    shape = (camera.height_px, camera.width_px)
    if vignetting == 0.0:
        return np.ones(shape, dtype=np.float32)
    x = (np.arange(camera.width_px, dtype=np.float64) - camera.cx_px) / camera.fx_px
    y = (np.arange(camera.height_px, dtype=np.float64) - camera.cy_px) / camera.fy_px
    rho2 = x[None, :] ** 2 + y[:, None] ** 2
    falloff = 1.0 / (1.0 + rho2) ** 2
    corner = float(falloff[[0, 0, -1, -1], [0, -1, 0, -1]].min())
    if corner >= 1.0:  # a one-pixel image at its principal point
        return np.ones(shape, dtype=np.float32)
    gain = 1.0 - vignetting * (1.0 - falloff) / (1.0 - corner)
    return np.ascontiguousarray(gain, dtype=np.float32)


def gamma_table(gamma: float) -> UInt8Image:
    """The uint8 gamma encoding of linear gray levels in steps of 1/16: 255 (v / 255)^(1 / gamma).

    Index i holds the encoding of v = i / 16, rounded; shape (255 * 16 + 1,).
    """
    linear = np.arange(255 * _GAMMA_STEPS + 1, dtype=np.float64) / (255.0 * _GAMMA_STEPS)
    table: UInt8Image = np.rint(255.0 * linear ** (1.0 / gamma)).astype(np.uint8)
    return table


def apply_sensor_effects(
    exposure: npt.NDArray[np.floating[Any]] | UInt8Image,
    effects: FrameEffects,
    *,
    config: SensorConfig | SensorEffects,
    vignette: Float32Array | None = None,
    gamma_lut: UInt8Image | None = None,
) -> UInt8Image:
    """Vignetting, exposure gain, pixel noise and gamma on an exposed image, quantised to uint8.

    In float32: the linear image times the vignette and the frame's gain, plus noise of
    ``noise_std_gray``, clipped to [0, 255]; then gamma-encoded (``gamma_table``) or rounded.

    Args:
        exposure: Shape (H, W) linear image in gray levels, uint8 (one render) or float (a
            blurred mean).
        effects: The frame's draws (draw_frame_effects).
        config: Sensor effects (noise_std_gray, vignetting, gamma), or their section.
        vignette: The per-pixel gain (:func:`vignetting_gain`) when vignetting > 0; a
            :class:`Sensor` passes the one it made.
        gamma_lut: ``gamma_table(gamma)`` when gamma != 1 (made here when not given).

    Returns:
        Shape (H, W) uint8 frame.

    Raises:
        InputError: If the image is not a finite 2-D array, or vignetting is asked for without
            a vignette of the image's shape.
    """
    sensor = resolve_sensor(config)
    image = np.asarray(exposure)
    if image.ndim != 2 or image.size == 0:
        msg = f"apply_sensor_effects: expected a non-empty (H, W) image, got shape {image.shape}"
        raise InputError(msg)
    vignetting = sensor.vignetting > 0.0
    gamma = sensor.gamma != 1.0
    if (
        image.dtype == np.uint8
        and effects.gain == 1.0
        and effects.noise_seed is None
        and not vignetting
        and not gamma
    ):
        return np.array(image, dtype=np.uint8)
    values = image.astype(np.float32)
    if image.dtype != np.uint8 and not np.all(np.isfinite(values)):
        msg = "apply_sensor_effects: the image holds NaN or inf"
        raise InputError(msg)
    if vignetting:
        if vignette is None or vignette.shape != image.shape:
            msg = (
                "apply_sensor_effects: vignetting needs vignette=vignetting_gain(camera, ...) "
                f"of shape {image.shape}"
            )
            raise InputError(msg)
        values *= vignette
    if effects.gain != 1.0:
        values *= np.float32(effects.gain)
    if effects.noise_seed is not None:
        rng = np.random.default_rng(effects.noise_seed)
        noise = np.asarray(rng.standard_normal(size=values.shape, dtype=np.float32))
        noise *= np.float32(sensor.noise_std_gray)
        values += noise
    np.clip(values, 0.0, 255.0, out=values)
    if gamma:
        table = gamma_table(sensor.gamma) if gamma_lut is None else gamma_lut
        values *= np.float32(_GAMMA_STEPS)
        index = np.rint(values).astype(np.intp)
        encoded: UInt8Image = table[index]
        return encoded
    frame: UInt8Image = np.rint(values).astype(np.uint8)
    return frame


class Sensor:
    """The lens-and-sensor stage of one camera: the effects with their per-camera tables.

    Args:
        config: The ``sensor`` section or its resolved effects; None = all off.
        camera: The camera whose frames it treats (the vignette's size and intrinsics).
    """

    def __init__(self, config: SensorConfig | SensorEffects | None, camera: CameraConfig) -> None:
        self.effects: SensorEffects = resolve_sensor(config)
        self.camera = camera
        #: Shape (H, W) vignetting gain, or None without vignetting.
        self.vignette: Float32Array | None = (
            vignetting_gain(camera, self.effects.vignetting)
            if self.effects.vignetting > 0.0
            else None
        )
        self._gamma_lut = gamma_table(self.effects.gamma) if self.effects.gamma != 1.0 else None

    def draw(self, rng: np.random.Generator, *, can_drop: bool) -> FrameEffects:
        """The random draws of one frame (:func:`draw_frame_effects`)."""
        return draw_frame_effects(rng, config=self.effects, can_drop=can_drop)

    def expose(
        self, exposure: npt.NDArray[np.floating[Any]] | UInt8Image, frame: FrameEffects
    ) -> UInt8Image:
        """The delivered frame of an exposed image (:func:`apply_sensor_effects`)."""
        return apply_sensor_effects(
            exposure,
            frame,
            config=self.effects,
            vignette=self.vignette,
            gamma_lut=self._gamma_lut,
        )


class Gyro:
    """The robot's yaw-rate gyro: the true mean rate over a frame plus bias and noise.

    One reading per frame: ``true + gyro_bias_radps + N(0, gyro_noise_radps^2)``, the noise
    drawn from the Generator passed (one standard normal per reading, drawn even when the
    noise is 0, so the sequence of draws does not depend on the numbers).

    An environment :meth:`start` s it with the episode's Generator and takes one
    :meth:`sample` per frame; :attr:`latest` is the frame's (true, reading) pair.

    Args:
        config: The ``sensor`` section or its resolved effects; None = ``SensorEffects()``
            (a Jackal's gyro).
    """

    def __init__(self, config: SensorConfig | SensorEffects | None) -> None:
        effects = SensorEffects() if config is None else resolve_sensor(config)
        self.noise_radps: float = effects.gyro_noise_radps
        self.bias_radps: float = effects.gyro_bias_radps
        self._rng: np.random.Generator | None = None
        #: (true mean yaw rate, reading) of the latest sample, rad/s.
        self.latest: tuple[float, float] = (0.0, 0.0)

    def start(self, rng: np.random.Generator) -> None:
        """Start an episode: draw from ``rng`` from now on, and read the robot at rest."""
        self._rng = rng
        self.sample(0.0)

    def sample(self, true_yaw_rate_radps: float) -> float:
        """Read one frame whose true mean yaw rate is given; kept in :attr:`latest`.

        Raises:
            InputError: Before :meth:`start`, or for a non-finite true rate.
        """
        if self._rng is None:
            msg = "Gyro.sample: no Generator; call start(rng) first"
            raise InputError(msg)
        reading = self.read(self._rng, true_yaw_rate_radps)
        self.latest = (float(true_yaw_rate_radps), reading)
        return reading

    def read(self, rng: np.random.Generator, true_yaw_rate_radps: float) -> float:
        """The reading of one frame whose true mean yaw rate is ``true_yaw_rate_radps``.

        Raises:
            InputError: For a non-finite true rate.
        """
        true = float(true_yaw_rate_radps)
        if not math.isfinite(true):
            msg = f"Gyro.read: expected a finite yaw rate, got {true_yaw_rate_radps!r}"
            raise InputError(msg)
        noise = float(rng.standard_normal())
        return true + self.bias_radps + self.noise_radps * noise
