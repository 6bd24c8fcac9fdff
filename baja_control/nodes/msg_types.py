"""ROS type name ("pkg/msg/Name") -> the rclpy message class."""

from __future__ import annotations

import importlib


def ros_class(msgtype: str) -> type:
    pkg, _, name = msgtype.split("/")
    cls: type = getattr(importlib.import_module(f"{pkg}.msg"), name)
    return cls
