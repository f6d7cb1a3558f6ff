"""Noise estimate, noise floors and exposure compensation of the tracker (issue #12)."""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np
import pytest

from taunav.errors import ConfigError
from taunav.perception import FeatureTracker, TrackerConfig
from taunav.perception.noise import estimate_noise_std, frame_mean_gray

from .synth import texture

#: The tracker with every noise measure of issue #12 switched off.
OFF = TrackerConfig(
    noise_eig_factor=0.0,
    noise_fast_factor=0.0,
    flow_significance=0.0,
    exposure_compensation=False,
)


def noisy(image: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    return np.clip(image + rng.normal(0.0, sigma, image.shape), 0, 255).astype(np.uint8)


def shift(image: np.ndarray, dx_px: float) -> np.ndarray:
    """The image moved right by dx_px (content at x appears at x + dx_px)."""
    matrix = np.array([[1.0, 0.0, dx_px], [0.0, 1.0, 0.0]])
    return cv2.warpAffine(image, matrix, image.shape[::-1], borderMode=cv2.BORDER_REFLECT)


@pytest.mark.parametrize("sigma", [2.0, 5.0, 9.0])
def test_noise_estimate_of_a_flat_and_of_a_sloped_image(sigma: float) -> None:
    # The mask cancels planar intensities, so a ramp (0.1 gray levels per pixel each way) plus
    # noise reads as the noise alone; 4,096 samples put the median within a few percent.
    rng = np.random.default_rng(1)
    rows, cols = np.mgrid[0:480, 0:752]
    for base in (np.full((480, 752), 128.0), 60.0 + 0.1 * rows + 0.1 * cols):
        assert estimate_noise_std(noisy(base, sigma, rng)) == pytest.approx(sigma, rel=0.08)


def test_noise_estimate_of_clean_and_tiny_images_is_zero() -> None:
    assert estimate_noise_std(np.full((240, 376), 77, dtype=np.uint8)) == 0.0
    assert estimate_noise_std(np.zeros((2, 50), dtype=np.uint8)) == 0.0


def test_frame_mean_gray_samples_every_eighth_pixel() -> None:
    image = np.zeros((16, 16), dtype=np.uint8)
    image[::8, ::8] = 200  # exactly the sampled pixels
    assert frame_mean_gray(image) == 200.0


def test_noise_corners_of_a_uniform_wall_give_no_features() -> None:
    # A uniform gray wall seen through sigma-5 noise: without the floors ORB finds corners in
    # the noise and LK follows them with a random flow; with them, no feature survives.
    rng = np.random.default_rng(2)
    wall = np.full((240, 376), 150.0)
    frames = [noisy(wall, 5.0, rng) for _ in range(4)]

    def features(config: TrackerConfig) -> int:
        tracker = FeatureTracker(config=config)
        total = 0
        for k, frame in enumerate(frames):
            field = tracker.update(frame, k / 60.0)
            total += 0 if field is None else field.size
        return total

    assert features(dataclasses.replace(OFF, fast_threshold=10)) > 100
    assert features(dataclasses.replace(TrackerConfig(), fast_threshold=10)) == 0


def test_still_texture_in_noise_is_dropped_and_moving_texture_kept() -> None:
    # A textured view that does not move: its flow is LK's noise alone, and its taus would be
    # |p| / noise (phantoms). A view moving 1.5 px per frame is far above that noise
    # (about 0.05 px here), so every cell keeps its features.
    rng = np.random.default_rng(3)
    scene = texture(rng, width_px=376, height_px=240, sigma_px=2.0).astype(np.float64)
    tracker = FeatureTracker()
    tracker.update(noisy(scene, 5.0, rng), 0.0)
    still = tracker.update(noisy(scene, 5.0, rng), 1 / 60)
    assert still is not None
    # Seen, but with zero flow: no taus from the noise, and not a blind camera either.
    assert still.size > 100
    assert np.count_nonzero(np.hypot(still.vx_pxps, still.vy_pxps)) <= 5
    assert tracker.stats.still > 100
    assert tracker.stats.noise_std_gray == pytest.approx(5.0, rel=0.3)
    unfiltered = FeatureTracker(config=OFF)
    unfiltered.update(noisy(scene, 5.0, rng), 0.0)
    assert (field := unfiltered.update(noisy(scene, 5.0, rng), 1 / 60)) is not None
    assert np.count_nonzero(np.hypot(field.vx_pxps, field.vy_pxps)) > 100  # what it removed

    tracker = FeatureTracker()
    tracker.update(noisy(scene, 5.0, rng), 0.0)
    moving = tracker.update(noisy(shift(scene, 1.5), 5.0, rng), 1 / 60)
    assert moving is not None
    assert moving.size > 100
    assert np.median(moving.vx_pxps) * (1 / 60) == pytest.approx(1.5, abs=0.05)


def test_exposure_compensation_removes_the_bias_of_a_gain_step() -> None:
    # The same 1 px shift with the second frame 12 % brighter (an auto-exposure step): LK,
    # which assumes constant brightness, is biased without compensation; scaled back to the
    # first frame's mean gray level, the flow is the shift again.
    rng = np.random.default_rng(4)
    scene = texture(rng, width_px=376, height_px=240, sigma_px=2.0).astype(np.float64) * 0.8
    first = scene.astype(np.uint8)
    second = np.clip(shift(scene, 1.0) * 1.12, 0, 255).astype(np.uint8)

    def error_px(config: TrackerConfig) -> float:
        tracker = FeatureTracker(config=config)
        tracker.update(first, 0.0)
        field = tracker.update(second, 1 / 60)
        assert field is not None
        assert field.size > 100
        return float(np.median(np.hypot(field.vx_pxps / 60 - 1.0, field.vy_pxps / 60)))

    compensated = error_px(dataclasses.replace(OFF, exposure_compensation=True))
    assert compensated < 0.03
    assert error_px(OFF) > 3 * compensated


def test_thesis_mode_keeps_the_reference_behaviour() -> None:
    # The floors belong to TRACKED mode; THESIS stays the reference implementation's tracker.
    rng = np.random.default_rng(5)
    frames = [noisy(np.full((240, 376), 150.0), 5.0, rng) for _ in range(3)]
    fields = []
    for config in (
        TrackerConfig.thesis(),
        dataclasses.replace(TrackerConfig.thesis(), noise_eig_factor=0.0),
    ):
        tracker = FeatureTracker(config=config)
        fields.append([tracker.update(f, k / 60.0) for k, f in enumerate(frames)][-1])
    assert fields[0] is not None
    assert fields[1] is not None
    np.testing.assert_array_equal(fields[0].x_px, fields[1].x_px)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("noise_eig_factor", -1.0),
        ("noise_fast_factor", float("nan")),
        ("flow_significance", "3"),
        ("noise_std_gray", -0.5),
        ("exposure_compensation", 1),
    ],
)
def test_noise_options_are_checked(key: str, value: object) -> None:
    with pytest.raises(ConfigError, match=f"TrackerConfig.{key}"):
        TrackerConfig(**{key: value})  # type: ignore[arg-type]
