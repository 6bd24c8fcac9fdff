"""A new car's parameter files: a commented copy of the shipped ones in a directory of its own.

``baja config init DIR`` copies the files that describe a car (vehicle, control, graph, CAN
and its databases, tyre, channel map, calibration targets, deploy settings) into ``DIR``,
each opened by a comment that says what it is and how baja finds it. Pointing
``BAJA_CONFIG_DIR`` at ``DIR`` makes every command read them first; a file left out of
``DIR`` is still found in the shipped configuration (:mod:`baja_control.params.paths`).

Nothing is overwritten: ``DIR`` must be new or empty. The copy is assembled in a hidden
sibling directory and renamed into place, so an interrupted run leaves no ``DIR`` that
looks complete.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

from baja_control.atomic import current_umask
from baja_control.errors import ConfigError
from baja_control.params.paths import config_dir

#: The files of a car, relative to the configuration directory, in the order they are listed.
CAR_FILES: tuple[str, ...] = (
    "vehicle.yaml",
    "control.yaml",
    "graph.yaml",
    "can.yaml",
    "baja_razr.tir",
    "car/car_graph.yaml",
    "can/damper_driver.dbc",
    "can/daq_logger.dbc",
    "channels/seed_edaq.yaml",
    "calibration/parameters.yaml",
    "calibration/targets.yaml",
    "systemd/deploy.yaml",
)

#: Line-comment marker of each file type that has one (a DBC file has none: copied as it is).
_COMMENT = {".yaml": "#", ".tir": "$"}


@dataclass(frozen=True)
class Scaffold:
    """What :func:`init_config` wrote: the directory, its files and where they came from."""

    directory: Path
    files: tuple[str, ...]
    source: Path

    @property
    def export_line(self) -> str:
        """The shell line that points baja at the copy."""
        return f"export BAJA_CONFIG_DIR={self.directory}"


def _header(name: str, source: Path, directory: Path, marker: str) -> str:
    lines = (
        f"Parameters of your car: a copy of baja's {name} (from {source}), made by `baja config init`.",
        "Edit the values here; each key's unit, range and source: `baja config show NODE`.",
        f"baja reads this directory first when BAJA_CONFIG_DIR={directory} is set;",
        "a file missing here is taken from the shipped configuration.",
    )
    return "".join(f"{marker} {line}\n" for line in lines) + f"{marker}\n"


def _refuse_existing(directory: Path) -> None:
    if directory.is_symlink() or (directory.exists() and not directory.is_dir()):
        raise ConfigError(f"'{directory}' exists and is not a directory; expected a new directory")
    if directory.is_dir() and any(directory.iterdir()):
        raise ConfigError(
            f"'{directory}' is not empty; expected a new or empty directory "
            "(files baja did not write are never replaced)"
        )


def init_config(directory: str | Path, source: Path | None = None) -> Scaffold:
    """Copy :data:`CAR_FILES` from ``source`` (default: the configuration directory) to ``directory``."""
    target = Path(directory).absolute()
    _refuse_existing(target)
    src = source if source is not None else config_dir()
    missing = [name for name in CAR_FILES if not (src / name).is_file()]
    if missing:
        raise ConfigError(f"{src} lacks {', '.join(missing)}; expected baja's configuration directory")
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    try:
        for name in CAR_FILES:
            out = staging / name
            out.parent.mkdir(parents=True, exist_ok=True)
            marker = _COMMENT.get(out.suffix)
            if marker is None:
                shutil.copyfile(src / name, out)
            else:
                text = (src / name).read_text(encoding="utf-8")
                out.write_text(_header(name, src, target, marker) + text, encoding="utf-8")
        os.chmod(staging, 0o777 & ~current_umask())
        # rename() replaces an empty directory and refuses a non-empty one (ENOTEMPTY), so
        # a directory filled meanwhile is never replaced
        try:
            os.rename(staging, target)
        except OSError as exc:
            raise ConfigError(f"'{target}' appeared or filled while copying ({exc.strerror})") from None
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return Scaffold(directory=target, files=CAR_FILES, source=src)
