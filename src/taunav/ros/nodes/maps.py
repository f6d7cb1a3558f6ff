"""The maps node's core (thesis 4.2's extra nodes): OpticalFlow in, keypoint map and histogram out.

The thesis ran two extra ROS nodes beside the pipeline, a keypoint map and an optical-flow
histogram, to see where the features and their flow lie in the image. :class:`MapsCore` keeps
the flow fields of the last ``maps.window_s`` seconds (message stamps) and, at most once per
``maps.period_s`` (the tick clock), accumulates them with
:class:`~taunav.perception.maps.FlowMaps` and draws the two figures ``taunav maps`` writes as
``keypoints.png`` and ``histogram.png`` (:mod:`taunav.io.map_figures`) into rgb8 images: the
same numbers, the same drawing code. It only looks: it publishes no command, and nothing else
depends on it, so the launch files start it only when asked (``maps:=true``).

Parameters (:func:`maps_specs`; ROS 1 with ``/`` for ``.``): ``maps.*`` (:class:`MapsOptions`),
and ``layout`` and ``tau.*``, the regions drawn and the taus the keypoints are coloured by, as
the Tau Computation node computes them. Taus are measured from the image centre (the node reads
no CameraInfo: a map to look at, not a measurement the robot acts on).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any, Final

from taunav.config import RunConfig, apply_overrides
from taunav.errors import ConfigError, TaunavError, did_you_mean
from taunav.io.map_figures import figure_rgb, histogram_figure, keypoint_map_figure
from taunav.perception.maps import FlowMaps, FlowMapsResult, MapConfig
from taunav.perception.roi import LayoutPreset, RoiLayout, TauFilterConfig
from taunav.ros.convert import ImageData, array_to_image, flow_from_wire
from taunav.ros.nodes.common import (
    _check_type,
    _default_log,
    _Problem,
    _Problems,
    _run_with,
    _Stamp,
    _stamp_problem,
    _StampGuard,
)
from taunav.ros.params import ParamSpec, config_specs, option_table

if TYPE_CHECKING:
    from collections.abc import Mapping

    from taunav.ros.convert import OpticalFlowData
    from taunav.ros.nodes.common import LogFn
    from taunav.types import FlowField

__all__ = [
    "MAPS_CONFIG_KEYS",
    "MAPS_SECTION",
    "TICK_PERIOD_S",
    "MapsCore",
    "MapsImages",
    "MapsOptions",
    "maps_specs",
]

#: The section of the maps options in parameter names: ``maps.period_s`` (ROS 1 ``~maps/period_s``).
MAPS_SECTION: Final = "maps"
#: Run-configuration keys the maps node takes: the regions and the tau filter it draws with.
MAPS_CONFIG_KEYS: Final = ("layout", "tau")
#: The adapters' timer period, seconds: they call :meth:`MapsCore.on_tick` this often, and the
#: core renders when ``maps.period_s`` has passed (so a period is never stretched to two ticks).
TICK_PERIOD_S: Final = 0.05


def _number(name: str, value: object, *, low: float, high: float) -> float:
    number = math.nan
    if not isinstance(value, bool) and isinstance(value, int | float):
        number = float(value)
    if not (math.isfinite(number) and low <= number <= high):
        msg = f"{MAPS_SECTION}.{name}: expected seconds in [{low:g}, {high:g}], got {value!r}"
        raise ConfigError(msg)
    return number


@dataclass(frozen=True)
class MapsOptions:
    """Options of the maps node (parameters ``maps.<name>``; ROS 1 ``~maps/<name>``).

    Attributes:
        period_s: Render and publish the two images at most once per this many seconds of the
            node's clock, in [0.1, 3600] (only while new flow arrived since the last ones).
        window_s: The maps accumulate the flow fields of the last this many seconds (message
            stamps), in [0.01, 3600].
        width_px: Width of the published images, pixels, in [320, 4096] (height: the figure's
            aspect ratio).
        grid_cols: Cells of the density map across the image.
        grid_rows: Cells of the density map down the image.
        bins: Logarithmic bins of the |v| and tau histograms.
        max_keypoints: Most features drawn on the keypoint map (every 2^k-th of the window).
    """

    period_s: float = 1.0
    window_s: float = 5.0
    width_px: int = 960
    grid_cols: int = 24
    grid_rows: int = 15
    bins: int = 50
    max_keypoints: int = 5000

    def __post_init__(self) -> None:
        object.__setattr__(self, "period_s", _number("period_s", self.period_s, low=0.1,
                                                     high=3600.0))  # fmt: skip
        object.__setattr__(self, "window_s", _number("window_s", self.window_s, low=0.01,
                                                     high=3600.0))  # fmt: skip
        width: object = self.width_px
        if isinstance(width, bool) or not isinstance(width, int) or not 320 <= width <= 4096:
            msg = f"{MAPS_SECTION}.width_px: expected an integer in [320, 4096], got {width!r}"
            raise ConfigError(msg)
        try:
            self.map_config()
        except ConfigError as exc:  # name the parameter, not the class behind it
            text = str(exc).replace("MapConfig.", f"{MAPS_SECTION}.")
            raise ConfigError(text) from None

    def map_config(self) -> MapConfig:
        """The grid, keypoint and histogram resolution of :class:`FlowMaps`."""
        return MapConfig(
            grid_cols=self.grid_cols, grid_rows=self.grid_rows, bins=self.bins,
            max_keypoints=self.max_keypoints,
        )  # fmt: skip


def maps_specs() -> tuple[ParamSpec, ...]:
    """Every parameter of the maps node in both adapters: ``maps.*``, ``layout``, ``tau.*``."""
    own = tuple(
        ParamSpec(f"{MAPS_SECTION}.{s.name}", s.default, s.description, s.type, s.choices)
        for s in option_table(MapsOptions)
    )
    return (*own, *config_specs(MAPS_CONFIG_KEYS))


@dataclass(frozen=True)
class MapsImages:
    """What the maps node publishes once per period.

    Attributes:
        keypoint_map: rgb8 image: the features coloured by tau, and the features per frame in
            each cell, the regions drawn (``taunav maps``'s keypoints.png).
        flow_histogram: rgb8 image: per region, the histograms of |v| and of tau
            (``taunav maps``'s histogram.png).
        result: The numbers drawn.
    """

    keypoint_map: ImageData
    flow_histogram: ImageData
    result: FlowMapsResult


class MapsCore:
    """The maps node: OpticalFlow in, a keypoint map and a flow histogram (rgb8) out.

    Args:
        options: Period, window and resolution (parameters ``maps.*``); None = defaults.
        layout: Regions drawn (parameter ``layout``).
        tau: Trim and minimum count of the region taus (parameters ``tau.*``); None = defaults.
        log: Where problems are reported.

    Raises:
        ConfigError: For a wrong options, layout or tau type.
    """

    node_name: Final = "maps"

    def __init__(
        self,
        *,
        options: MapsOptions | None = None,
        layout: LayoutPreset = LayoutPreset.REFERENCE,
        tau: TauFilterConfig | None = None,
        log: LogFn = _default_log,
    ) -> None:
        chosen = MapsOptions() if options is None else options
        _check_type("MapsCore options", chosen, MapsOptions)
        tau_config = TauFilterConfig() if tau is None else tau
        _check_type("MapsCore tau", tau_config, TauFilterConfig)
        _check_type("MapsCore layout", layout, LayoutPreset)
        self._options = chosen
        self._run = _run_with(tau=tau_config, layout=layout)
        self._log = log
        self._problems = _Problems(log)
        self._guard = _StampGuard()
        self._window: deque[FlowField] = deque()
        self._frame_id = ""
        self._fresh = False  # flow arrived since the last images
        self._last_render_s: float | None = None

    @property
    def options(self) -> MapsOptions:
        """The maps options in use."""
        return self._options

    @property
    def run_config(self) -> RunConfig:
        """The configuration the ``layout`` and ``tau.*`` parameters address."""
        return self._run

    @property
    def layout(self) -> RoiLayout:
        """The regions drawn."""
        return RoiLayout.preset(self._run.layout)

    @property
    def frames(self) -> int:
        """Flow fields in the window."""
        return len(self._window)

    def check(self, values: Mapping[str, Any]) -> tuple[MapsOptions, RunConfig]:
        """The options and configuration ``values`` would give, changing nothing.

        Args:
            values: Parameter name (of :func:`maps_specs`) -> value in its ROS form.

        Raises:
            ConfigError: Naming the parameter, for an unknown one or a value refused.
        """
        names = [s.name for s in maps_specs()]
        for name in values:
            if name not in names:
                msg = f"unknown parameter '{name}' of node maps{did_you_mean(name, names)}"
                raise ConfigError(msg)
        prefix = f"{MAPS_SECTION}."
        own = {k.removeprefix(prefix): v for k, v in values.items() if k.startswith(prefix)}
        config = {k: v for k, v in values.items() if not k.startswith(prefix)}
        return apply_overrides(self._options, own), apply_overrides(self._run, config)

    def apply(self, values: Mapping[str, Any]) -> None:
        """Change parameters (names of :func:`maps_specs`, values in their ROS form), all or none.

        Raises:
            ConfigError: Naming the parameter, for an unknown one or a value refused; the core
                keeps its values then.
        """
        self._options, self._run = self.check(values)
        self._fresh = bool(self._window)  # redraw with the new values

    def parameter_values(self) -> dict[str, object]:
        """The value of every parameter in use (configuration form: enums, tuples)."""
        values: dict[str, object] = {
            f"{MAPS_SECTION}.{f.name}": getattr(self._options, f.name) for f in fields(MapsOptions)
        }
        for spec in config_specs(MAPS_CONFIG_KEYS):
            value: Any = self._run
            for part in spec.name.split("."):
                value = getattr(value, part)
            values[spec.name] = value
        return values

    def reset(self) -> None:
        """Forget the window and the stamps."""
        self._window.clear()
        self._guard.reset()
        self._fresh = False
        self._last_render_s = None

    def on_flow(self, msg: OpticalFlowData) -> None:
        """Add one flow field to the window (an unusable message is logged and ignored)."""
        try:
            field = flow_from_wire(msg)
        except TaunavError as exc:
            self._problems.report(_Problem.FLOW, f"maps: OpticalFlow dropped: {exc}")
            return
        verdict = self._guard.check(field.stamp_s, clock_reset_s=self._run.safety.clock_reset_s)
        if verdict in (_Stamp.INVALID, _Stamp.STALE):
            _stamp_problem(self._problems, "maps OpticalFlow", verdict, field.stamp_s,
                           self._guard.last_s)  # fmt: skip
            return
        if verdict is _Stamp.RESTART:
            self._problems.report(
                _Problem.RESTART, f"maps: the clock jumped back to {field.stamp_s:.3f} s: "
                "the maps start over",
            )  # fmt: skip
            self._window.clear()
        size = (field.width_px, field.height_px)
        if self._window and (self._window[-1].width_px, self._window[-1].height_px) != size:
            self._problems.report(
                _Problem.SIZE, f"maps: flow of {size[0]}x{size[1]} images after "
                f"{self._window[-1].width_px}x{self._window[-1].height_px}: the maps start over",
            )  # fmt: skip
            self._window.clear()
        self._guard.accept(field.stamp_s)
        self._window.append(field)
        self._frame_id = msg.frame_id
        self._fresh = True
        self._problems.recovered()

    def _trim(self) -> None:
        if not self._window:
            return
        # Fields of the last window_s seconds; the newest always stays.
        oldest_s = self._window[-1].stamp_s - self._options.window_s
        while len(self._window) > 1 and self._window[0].stamp_s <= oldest_s:
            self._window.popleft()

    def maps(self) -> FlowMapsResult:
        """The numbers of the window now (zero counts and missing means without flow)."""
        self._trim()
        maps = FlowMaps(self.layout, tau=self._run.tau, config=self._options.map_config())
        for field in self._window:
            maps.add(field)
        return maps.result()

    def render(self) -> MapsImages:
        """Draw the two images of the window now, whether or not a period has passed.

        Stamped with the newest flow field's stamp (0 without one) and its frame.
        """
        result = self.maps()
        stamp_s = self._window[-1].stamp_s if self._window else 0.0
        caption = (
            f"last {self._options.window_s:g} s: {result.frames} flow fields, "
            f"{result.width_px}x{result.height_px} px"
        )
        width = self._options.width_px
        layout = self.layout
        images = []
        for fig in (keypoint_map_figure(result, layout, caption=caption),
                    histogram_figure(result, caption=caption)):  # fmt: skip
            rgb = figure_rgb(fig, width_px=width)
            # array_to_image takes BGR (OpenCV's order) and writes rgb8.
            images.append(array_to_image(rgb[..., ::-1], stamp_s=stamp_s,
                                         frame_id=self._frame_id, encoding="rgb8"))  # fmt: skip
        self._fresh = False
        return MapsImages(keypoint_map=images[0], flow_histogram=images[1], result=result)

    def on_tick(self, now_s: float) -> MapsImages | None:
        """The images, when ``maps.period_s`` has passed on this clock and new flow arrived.

        Args:
            now_s: The node's clock, seconds (a clock that went back starts a new period).

        Returns:
            The images, or None: no new flow since the last ones, the period not over, or a
            time that is not finite (logged).
        """
        try:
            now = float(now_s)
        except (TypeError, ValueError):
            now = math.nan
        if not math.isfinite(now):
            self._problems.report(_Problem.CLOCK, f"maps: tick at {now_s!r} is not a finite time")
            return None
        last = self._last_render_s
        if last is not None and last <= now < last + self._options.period_s:
            return None
        if not self._fresh:
            return None
        self._last_render_s = now
        return self.render()
