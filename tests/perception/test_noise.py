"""Noise estimate, noise floors and exposure compensation of the tracker (issue #12)."""

from __future__ import annotations

import dataclasses

import cv2
import numpy as np
import pytest

from taunav.config.perception import Derotation
from taunav.errors import ConfigError
from taunav.perception import FeatureTracker, TrackerConfig
from taunav.perception.noise import estimate_noise_std, frame_mean_gray
from taunav.perception.significance import significance_cells
from taunav.perception.spans import span_velocity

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


def test_significance_cells_are_rings_and_sectors_round_the_centre() -> None:
    # 752x480: centre (375.5, 239.5), ring edges 1/16, 1/8, 1/4, 1/2 of 376 px = 23.5, 47,
    # 94, 188 px; 8 sectors of 45 degrees from +x (image y points down, so +90 deg is below).
    cx, cy = 375.5, 239.5
    points = np.array([
        [cx + 10.0, cy],  # r 10: innermost ring, one cell -> 0
        [cx - 20.0, cy + 5.0],  # r 20.6 at 166 deg: still the innermost -> 0
        [cx + 30.0, cy],  # r 30: ring 1, sector 0 -> 1
        [cx, cy + 100.0],  # r 100: ring 3, 90 deg = sector 2 -> 1 + 2 x 8 + 2 = 19
        [cx - 200.0, cy],  # r 200: ring 4, 180 deg = sector 4 -> 1 + 3 x 8 + 4 = 29
        [751.0, 0.0],  # r 445 at -32.5 deg = 327.5 deg: sector 7 -> 1 + 24 + 7 = 32
    ])  # fmt: skip
    cells = significance_cells(points, width_px=752, height_px=480)
    assert cells.tolist() == [0, 0, 1, 19, 29, 32]


def test_still_centre_beside_an_expanding_view_stays_still() -> None:
    # A straight motion's flow is r / tau: features near the focus of expansion barely move
    # while a side wall 60 px out moves 1 px per frame. Here the disc within 40 px of the
    # centre is still and the rest zooms by 2 % (1.2 px at 60 px). A grid cell beside the
    # centre held both kinds, the moving ones passed its median test and the still ones
    # with them, each with a noise flow and so a phantom tau |p| / noise of about 1 s.
    rng = np.random.default_rng(5)
    scene = texture(rng, width_px=376, height_px=240, sigma_px=2.0).astype(np.float64)
    centre = (187.5, 119.5)
    zoom = cv2.getRotationMatrix2D(centre, 0.0, 1.02)
    zoomed = cv2.warpAffine(scene, zoom, (376, 240), borderMode=cv2.BORDER_REFLECT)
    yy, xx = np.mgrid[0:240, 0:376]
    disc = np.hypot(xx - centre[0], yy - centre[1]) < 40.0
    moved = np.where(disc, scene, zoomed)
    inner = outer = moving_inner = moving_outer = 0
    for _ in range(6):
        tracker = FeatureTracker()
        tracker.update(noisy(scene, 5.0, rng), 0.0)
        field = tracker.update(noisy(moved, 5.0, rng), 1 / 60)
        assert field is not None
        radius = np.hypot(field.x_px - centre[0], field.y_px - centre[1])
        flowing = np.hypot(field.vx_pxps, field.vy_pxps) > 0.0
        inner += int(np.count_nonzero(radius < 25.0))
        outer += int(np.count_nonzero(radius > 55.0))
        moving_inner += int(np.count_nonzero(flowing & (radius < 25.0)))
        moving_outer += int(np.count_nonzero(flowing & (radius > 55.0)))
    assert inner >= 30
    assert outer >= 300
    assert moving_inner <= 0.1 * inner
    assert moving_outer >= 0.9 * outer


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


def shifted_sequence(
    scene: np.ndarray, steps_px: list[float], sigma: float, rng: np.random.Generator
) -> list[np.ndarray]:
    """The scene moved right by the running sum of ``steps_px``, one frame per step, in noise."""
    frames, offset = [noisy(scene, sigma, rng)], 0.0
    for step in steps_px:
        offset += step
        frames.append(noisy(shift(scene, offset), sigma, rng))
    return frames


def flows(config: TrackerConfig, frames: list[np.ndarray]) -> list[np.ndarray]:
    """Per frame after the first, the vx (px/s at 60 Hz) of the moving features."""
    tracker = FeatureTracker(config=config)
    out = []
    for k, frame in enumerate(frames):
        field = tracker.update(frame, k / 60.0)
        if field is not None:
            out.append(field.vx_pxps[field.vx_pxps != 0.0])
    return out


def test_a_span_averages_the_noise_out_of_a_steady_flow() -> None:
    # The view moves 0.2 px per frame (12 px/s at 60 Hz), as a far wall does. Per frame, LK's
    # error at sigma 5 (about 0.04 px here) is 20 % of that; over a 0.1 s span of 6 frames the
    # displacement is 1.2 px and the error hardly larger, so the spread of the measured
    # velocities across features shrinks several-fold, about the true 12 px/s.
    rng = np.random.default_rng(7)
    scene = texture(rng, width_px=376, height_px=240, sigma_px=2.0).astype(np.float64)
    frames = shifted_sequence(scene, [0.2] * 8, 5.0, rng)
    per_frame = flows(TrackerConfig(flow_span_s=0.0), frames)[-1]
    spanned = flows(TrackerConfig(), frames)[-1]  # default span 0.1 s
    assert per_frame.size > 100
    assert spanned.size > 100
    assert np.median(spanned) == pytest.approx(12.0, rel=0.05)
    assert np.std(spanned) < 0.4 * np.std(per_frame)


def test_a_span_restarts_when_the_view_changes_its_motion() -> None:
    # 5 frames at +0.5 px per frame (+30 px/s), then the motion reverses to -0.5 px per frame
    # (a turn the other way): the span restarts, so the first frame after the change reads
    # the new -30 px/s, not a mean of old and new (+20 px/s over the 6-frame span), and
    # every later frame reads -30 px/s too, its span starting at the change.
    rng = np.random.default_rng(8)
    scene = texture(rng, width_px=376, height_px=240, sigma_px=2.0).astype(np.float64)
    frames = shifted_sequence(scene, [0.5] * 5 + [-0.5] * 4, 5.0, rng)
    tracker = FeatureTracker()
    medians = []
    for k, frame in enumerate(frames):
        field = tracker.update(frame, k / 60.0)
        if field is not None:
            medians.append(float(np.median(field.vx_pxps)))
    assert medians[:5] == pytest.approx([30.0] * 5, abs=1.0)
    assert medians[5:] == pytest.approx([-30.0] * 4, abs=1.0)
    assert tracker.stats.span_restarts == 1


def test_derotation_keeps_the_flow_per_frame() -> None:
    # The rotational flow removed by derotation=imu is that at the current position, so the
    # tracker does not average over a span then: its velocities are those of span 0.
    rng = np.random.default_rng(9)
    scene = texture(rng, width_px=376, height_px=240, sigma_px=2.0).astype(np.float64)
    frames = shifted_sequence(scene, [0.2] * 8, 5.0, rng)
    imu = flows(TrackerConfig(derotation=Derotation.IMU), frames)
    per_frame = flows(TrackerConfig(flow_span_s=0.0), frames)
    assert all(np.array_equal(a, b) for a, b in zip(imu, per_frame, strict=True))


def test_a_span_reads_the_tau_a_one_frame_flow_reads() -> None:
    # An approach at constant speed: p = c / tau with c = 1000 px s, tau = 2 s at this frame,
    # the feature 500 px right of the centre. Over a 0.1 s span it moved c / 2 - c / 2.1 =
    # 23.81 px: mean velocity 238.1 px/s, |p| / v = 2.1 s = tau + span. One frame (1/60 s)
    # would have read tau + 1/60 s; the span's velocity is scaled to read that too.
    # A track spanning one frame is left alone, and so is a still one (zero flow).
    dt_s, span_s, c, tau_s = 1.0 / 60.0, 0.1, 1000.0, 2.0
    centre = (375.5, 239.5)
    moved = np.array([[c / tau_s - c / (tau_s + span_s), 0.0], [3.0, 4.0], [0.0, 0.0]])
    elapsed = np.array([span_s, dt_s, span_s])
    points = np.array([[centre[0] + 500.0, centre[1]], [100.0, 100.0], [400.0, 300.0]])
    velocity = span_velocity(moved, elapsed, points, dt_s=dt_s, centre_px=centre)
    assert 500.0 / velocity[0, 0] == pytest.approx(tau_s + dt_s, rel=1e-12)
    assert velocity[1].tolist() == [3.0 / dt_s, 4.0 / dt_s]
    assert velocity[2].tolist() == [0.0, 0.0]


def test_a_span_under_one_frame_of_tau_stays_continuous_and_increasing() -> None:
    # Below r = span the factor stays at span / dt = 6: r = 0.05 s reads 0.05 / 6 s, r = 0.1 s
    # (the joint) reads 1/60 s from either side, and r = 0.2 s reads 0.2 - (0.1 - 1/60) s.
    dt_s, span_s = 1.0 / 60.0, 0.1
    radius = 100.0
    r_s = np.array([0.05, 0.1, 0.2])
    moved = np.stack([radius / r_s * span_s, np.zeros(3)], axis=1)
    points = np.array([[radius, 0.0]] * 3)
    velocity = span_velocity(moved, np.full(3, span_s), points, dt_s=dt_s, centre_px=(0.0, 0.0))
    read = radius / velocity[:, 0]
    assert read == pytest.approx([0.05 * dt_s / span_s, dt_s, 0.2 - span_s + dt_s], rel=1e-12)
