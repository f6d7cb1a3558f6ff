"""The navigation pipeline: image + stamp in, command + diagnostics out (DESIGN.md section 1).

:class:`Pipeline` chains the three stages of the thesis's ROS graph (section 4.2):
:class:`FlowStage` (Optical Flow node), :class:`TauStage` (Tau Computation node) and
:class:`ControlStage` (Controller node). The simulator's runs, replay and the combined ROS node
use the pipeline; the three-node chain runs one stage per node. Seams carry wire precision, and
one pooling rule and one principal-point default hold everywhere (:mod:`taunav.pipeline.stages`).
"""

from __future__ import annotations

from taunav.pipeline.pipeline import Pipeline, PipelineStep, YawRateIntegral
from taunav.pipeline.stages import (
    ControlStage,
    FlowStage,
    PipelineConfig,
    TauStage,
    TauStageOutput,
    flow_at_wire_precision,
)

__all__ = [
    "ControlStage",
    "FlowStage",
    "Pipeline",
    "PipelineConfig",
    "PipelineStep",
    "TauStage",
    "TauStageOutput",
    "YawRateIntegral",
    "flow_at_wire_precision",
]
