"""Perception: camera frames -> sparse optical flow -> per-feature tau -> tau per region.

The pipeline of thesis chapter 5 (DESIGN.md section 1): :class:`FeatureTracker` (5.1) makes a
:class:`~taunav.types.FlowField` from each frame; :func:`tau_from_flow` gives every feature's
``|tau| = |p| / |p_dot|`` (3.1, 5.2); a :class:`RoiLayout` groups features into regions and
:func:`roi_taus_from_flow` / :class:`TauAccumulator` reduce each region to a trimmed mean
(5.2, Listing 5.1) as a :class:`~taunav.types.RoiTaus`. :func:`annotate_frame` draws it all.
"""

from __future__ import annotations

from taunav.perception.accumulate import (
    FrameSamples,
    TauAccumulator,
    frame_samples,
    region_taus_from_flow,
    roi_taus_from_flow,
)
from taunav.perception.draw import annotate_frame
from taunav.perception.flow import (
    Detector,
    FbCheck,
    FeatureTracker,
    LkParams,
    TrackerConfig,
    TrackerMode,
    TrackerStats,
    check_frame,
)
from taunav.perception.roi import (
    LayoutPreset,
    Region,
    RegionTaus,
    RoiLayout,
    TauFilterConfig,
    trim_sorted,
    trimmed_mean,
)
from taunav.perception.tau import (
    MAX_TAU_S,
    FeaturePosition,
    FeatureTaus,
    check_principal_point,
    tau_from_flow,
)

__all__ = [
    "MAX_TAU_S",
    "Detector",
    "FbCheck",
    "FeaturePosition",
    "FeatureTaus",
    "FeatureTracker",
    "FrameSamples",
    "LayoutPreset",
    "LkParams",
    "Region",
    "RegionTaus",
    "RoiLayout",
    "TauAccumulator",
    "TauFilterConfig",
    "TrackerConfig",
    "TrackerMode",
    "TrackerStats",
    "annotate_frame",
    "check_frame",
    "check_principal_point",
    "frame_samples",
    "region_taus_from_flow",
    "roi_taus_from_flow",
    "tau_from_flow",
    "trim_sorted",
    "trimmed_mean",
]
