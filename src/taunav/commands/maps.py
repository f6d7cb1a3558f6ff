"""``taunav maps SOURCE ...``: where flow and taus lie in the image (thesis 4.2, 5.2, ch. 8).

Each SOURCE is one of:

- a bundled world id or a world ``.yaml`` file: one closed-loop episode with the default
  controller (``--seed``, the run configuration of ``--config`` / ``--set``), and the flow
  fields of its sense phases (the frames whose taus the controller pools);
- a ROS 1 / ROS 2 bag (``.bag``, ``.mcap``, ``.db3`` or a rosbag2 folder; ``--image-topic``);
- a video file, or a folder of images (``--fps``): every frame pair.

Writes to ``--out`` (one sub-folder per source when there are several, named after it):
``maps.json`` (per region of ``--layout``: mean flow magnitude in px/s, the mean flow vector,
features per frame, the pooled taus' trimmed mean and spread (thesis 5.2 filter), median and
quartiles; the heat maps' cells; the histograms' edges and counts; missing values are null)
and ``regions.png`` (the averaged flow field with the regions, and per-region bars),
``heatmap.png`` (feature density and mean flow over the image), ``keypoints.png`` (features
coloured by tau, thesis fig. 5.6) and ``histogram.png`` (flow magnitude and tau per region).
``--layout`` is the layout the maps report; the run's controller keeps the configured
``layout`` key. Prints one JSON line per source on stdout. Exit 2 with one line for a missing
source, an unknown layout or bad options.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from taunav.commands.options import add_config_arguments, overrides_from_args
from taunav.errors import InputError, TaunavError

if TYPE_CHECKING:
    import argparse
    from collections.abc import Iterable

    import numpy as np
    import numpy.typing as npt

    from taunav.config.run import RunConfig
    from taunav.experiments.maps import MapSet
    from taunav.perception.roi import RoiLayout

__all__ = ["LAYOUTS", "add_arguments", "main"]

#: Layouts ``--layout`` accepts (thesis ch. 8: 5 and 8 regions).
LAYOUTS = ("reference", "eight")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``taunav maps``."""
    parser.add_argument(
        "sources", nargs="+", metavar="SOURCE",
        help="bundled world id, world .yaml, bag (.bag/.mcap/.db3/rosbag2 folder), video, or "
        "folder of images",
    )  # fmt: skip
    parser.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    parser.add_argument(
        "--layout", choices=LAYOUTS, default="reference",
        help="regions the maps report: reference (5, default) or eight",
    )  # fmt: skip
    parser.add_argument(
        "--seed", type=int, default=0, metavar="N", help="episode seed for a world (default 0)"
    )
    parser.add_argument(
        "--fps", type=float, default=None, metavar="F",
        help="frame rate; required for an image folder, overrides a video's own rate",
    )  # fmt: skip
    parser.add_argument(
        "--image-topic", default=None, metavar="TOPIC",
        help="image topic of a bag (default: /front/image_raw or the only image topic)",
    )  # fmt: skip
    add_config_arguments(parser)
    parser.add_argument("--no-plots", action="store_true", help="write maps.json only")


def _is_world(source: str) -> bool:
    from taunav.sim.world_files import bundled_world_ids

    path = Path(source)
    return source in bundled_world_ids() or (
        path.suffix.lower() in {".yaml", ".yml"} and path.is_file()
    )


def _maps_of(source: str, args: argparse.Namespace, config: RunConfig, layout: RoiLayout
             ) -> MapSet:  # fmt: skip
    from taunav.commands.flow import is_bag
    from taunav.experiments.maps import maps_of_frames, maps_of_world

    if _is_world(source):
        return maps_of_world(source, config=config, layouts=(layout,), seed=args.seed)
    path = Path(source)
    if not path.exists():
        msg = f"{source}: not a bundled world id, and no such file or folder"
        raise InputError(msg)
    if is_bag(path):
        from taunav.io.bags import iter_bag_images

        frames: Iterable[tuple[npt.NDArray[np.generic], float]] = (
            (frame, stamp_s) for stamp_s, frame in iter_bag_images(path, topic=args.image_topic)
        )
    else:
        from taunav.io.video import iter_frames

        frames = iter_frames(path, fps=args.fps)
    return maps_of_frames(frames, config=config, layouts=(layout,), source=path.name)


def _folder_name(source: str) -> str:
    name = Path(source).name or source
    return Path(name).stem if Path(name).suffix else name


def main(args: argparse.Namespace) -> int:
    """Run ``taunav maps``; 0 on success, 2 with one line on stderr for bad input."""
    try:
        return _run(args)
    except TaunavError as exc:
        print(f"taunav maps: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        where = exc.filename if exc.filename is not None else args.out
        print(f"taunav maps: error: {where}: {exc.strerror or exc}", file=sys.stderr)
        return 2


def _run(args: argparse.Namespace) -> int:
    from taunav.config import run_config
    from taunav.experiments.maps import write_maps
    from taunav.perception.roi import RoiLayout

    config = run_config(overrides_from_args(args))
    layout = RoiLayout.preset(args.layout)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        msg = f"--out {out}: exists and is not a folder"
        raise InputError(msg)
    names = [_folder_name(s) for s in args.sources]
    if len(set(names)) != len(names):
        msg = f"sources {args.sources}: two share the folder name; give them one at a time"
        raise InputError(msg)
    for source, name in zip(args.sources, names, strict=True):
        maps = _maps_of(source, args, config, layout)
        folder = out / name if len(args.sources) > 1 else out
        written = write_maps(folder, maps, plots=not args.no_plots)
        result = maps.results[0]
        summary = {
            "source": source,
            "layout": layout.name,
            "frames": result.frames,
            "out": str(folder),
            "files": [p.name for p in written],
            "tau_mean_s": {r.name: r.to_json()["tau_mean_s"] for r in result.regions},
        }
        print(json.dumps(summary, allow_nan=False))
    return 0
