"""Child process: run a launch file as ``ros2 launch`` does, with the launch Python API.

    python launch_runner.py LAUNCH_FILE [name:=value ...]

Ends with the launch (its exit code); SIGINT/SIGTERM shut the launch down like Ctrl-C.
"""

from __future__ import annotations

import sys

from launch import LaunchDescription, LaunchService
from launch.actions import IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource


def main() -> int:
    path, pairs = sys.argv[1], sys.argv[2:]
    arguments = [tuple(p.split(":=", 1)) for p in pairs]
    service = LaunchService(argv=pairs)
    service.include_launch_description(
        LaunchDescription([IncludeLaunchDescription(PythonLaunchDescriptionSource(path), launch_arguments=arguments)])
    )
    return service.run()


if __name__ == "__main__":
    raise SystemExit(main())
