"""A rosbags type store that knows ROS 2 Jazzy's standard types and baja_msgs."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

from baja_control.errors import FileFormatError
from baja_control.params.paths import package_share, source_checkout

if TYPE_CHECKING:
    from rosbags.interfaces.typing import Typesdict


def baja_msg_dir() -> Path:
    """Where the baja_msgs ``.msg`` files are: the installed share of ``baja_msgs`` (the
    definitions the built message types come from), else the source checkout's
    ``baja_msgs/msg``; FileFormatError if neither has them."""
    share = package_share("baja_msgs")
    if share is not None and (share / "msg").is_dir():
        return share / "msg"
    tree = source_checkout()
    if tree is not None and (tree / "baja_msgs" / "msg").is_dir():
        return tree / "baja_msgs" / "msg"
    raise FileFormatError(
        "baja_msgs message definitions not found: package 'baja_msgs' is not installed "
        "(no share/baja_msgs/msg in the ament index or sys.prefix) and this is not a source "
        "checkout; expected a ROS install or a checkout with baja_msgs/msg"
    )


@lru_cache(maxsize=1)
def typestore() -> Typestore:
    """Jazzy standard types plus every baja_msgs message."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types: Typesdict = {}
    for path in sorted(baja_msg_dir().glob("*.msg")):
        types.update(get_types_from_msg(path.read_text(encoding="utf-8"), f"baja_msgs/msg/{path.stem}"))
    store.register(types)
    return store
