"""Find configuration files by name: as given, or in the configuration directory.

The configuration directory is, in this order:

1. ``$BAJA_CONFIG_DIR`` when set (an explicit choice);
2. the source tree's ``config/`` when this code runs from a checkout (``package.xml``
   beside it): the code and its parameter files then come from the same commit;
3. the installed share of package ``baja`` (``<prefix>/share/baja/config``): found through
   the ament index (``AMENT_PREFIX_PATH``, a ROS install or a sourced colcon workspace),
   else in ``sys.prefix`` (a pip install of the package, which installs the same share).

There is no fall-back to the parameters' declared defaults: a command that cannot find
its file stops with a one-line ConfigError naming what it looked for and where.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from baja_control.errors import ConfigError, missing_file

#: The package this code is installed as (``share/baja``) and its source tree, if a checkout.
PACKAGE = "baja"
SOURCE_TREE = Path(__file__).resolve().parents[2]
SOURCE_CONFIG_DIR = SOURCE_TREE / "config"
#: ament's marker of an installed package: ``<prefix>/<RESOURCE_INDEX>/<package>``.
RESOURCE_INDEX = Path("share") / "ament_index" / "resource_index" / "packages"


def source_checkout() -> Path | None:
    """The source tree this code runs from, or None when it runs from an install."""
    return SOURCE_TREE if (SOURCE_TREE / "package.xml").is_file() else None


def package_share(package: str) -> Path | None:
    """``<prefix>/share/<package>`` of an installed ament package, or None.

    The ament index first (ament_index_python over ``AMENT_PREFIX_PATH``), then
    ``sys.prefix`` (the package installed by pip into this interpreter's prefix).
    """
    try:
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory(package, print_warning=False))
    except (ImportError, LookupError, OSError, ValueError):  # not a ROS install, or not installed there
        pass
    if (Path(sys.prefix) / RESOURCE_INDEX / package).is_file():
        return Path(sys.prefix) / "share" / package
    return None


def config_dirs() -> list[Path]:
    """The configuration directories that exist, in search order (module docstring)."""
    dirs: list[Path] = []
    if os.environ.get("BAJA_CONFIG_DIR"):
        dirs.append(Path(os.environ["BAJA_CONFIG_DIR"]))
    if source_checkout() is not None:
        dirs.append(SOURCE_CONFIG_DIR)
    share = package_share(PACKAGE)
    if share is not None:
        dirs.append(share / "config")
    return [d for d in dirs if d.is_dir()]


def config_dir() -> Path:
    """The configuration directory (the first of :func:`config_dirs`); ConfigError if none."""
    dirs = config_dirs()
    if not dirs:
        prefixes = os.environ.get("AMENT_PREFIX_PATH") or "unset"
        raise ConfigError(
            f"no configuration directory: {SOURCE_TREE} is not a source checkout and package "
            f"'{PACKAGE}' is not installed (AMENT_PREFIX_PATH: {prefixes}; {sys.prefix}); "
            "expected a ROS install with share/baja/config, or set BAJA_CONFIG_DIR"
        )
    return dirs[0]


def resolve_config(name: str | os.PathLike[str], key: str = "file") -> Path:
    """The path of configuration file ``name``; ConfigError naming ``key`` if absent.

    An absolute path or one that exists relative to the working directory is taken as
    given; any other name is looked up in :func:`config_dirs`.
    """
    path = Path(name)
    if path.is_absolute() or path.exists():
        if path.exists():
            return path
        raise ConfigError(missing_file(_what(key), name, "expected a readable file"))
    dirs = config_dirs() or [config_dir()]  # config_dir() raises: no directory to look in
    for d in dirs:
        if (d / path).exists():
            return d / path
    raise ConfigError(missing_file(_what(key), name, f"looked in {', '.join(str(d) for d in dirs)}"))


def _what(key: str) -> str:
    """How a missing file's message names who asked for it: an option (``--vehicle``) or a
    description (``vehicle file``, ``road``) as given, a node parameter (a name with ``_`` or
    ``.``) as ``parameter 'dbc_file'``."""
    return f"parameter '{key}'" if not key.startswith("-") and ("_" in key or "." in key) else key
