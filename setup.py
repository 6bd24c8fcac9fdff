"""ament_python package ``baja``: the Python packages baja_control and baja_sim.

Installs the ``baja`` command line and one executable per ROS node under
``lib/baja`` (where ``ros2 run baja <node>`` looks, see setup.cfg).
"""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "baja"

#: ROS node executables: name -> entry point. Each is `ros2 run baja <name>`.
NODES: dict[str, str] = {
    "vehicle_simulator": "baja_sim.sim_nodes.vehicle_simulator:main",
    "sensor_emulator": "baja_sim.sim_nodes.sensor_emulator:main",
    "system_controller": "baja_control.nodes.system_controller:main",
    "damper_controller": "baja_control.nodes.damper_controller:main",
    "control_stack": "baja_control.nodes.control_stack:main",
    "recorder": "baja_control.nodes.recorder:main",
    "damper_driver": "baja_control.nodes.damper_driver:main",
    "damper_driver_sim": "baja_sim.sim_nodes.damper_driver_sim:main",
    "live_view": "baja_control.nodes.live_view:main",
    "daq_bridge": "baja_control.nodes.daq_bridge:main",
    "lifecycle_manager": "baja_control.nodes.lifecycle_manager:main",
}

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=["baja_control", "baja_control.*", "baja_sim", "baja_sim.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml") + glob("config/*.tir") + glob("config/*.json")),
        (f"share/{PACKAGE}/config/roads", glob("config/roads/*")),
        (f"share/{PACKAGE}/config/channels", glob("config/channels/*")),
        (f"share/{PACKAGE}/config/calibration", glob("config/calibration/*")),
        (f"share/{PACKAGE}/config/dds", glob("config/dds/*")),
        (f"share/{PACKAGE}/config/can", glob("config/can/*")),
        (f"share/{PACKAGE}/config/car", glob("config/car/*")),
        (f"share/{PACKAGE}/config/foxglove", glob("config/foxglove/*")),
        (f"share/{PACKAGE}/config/rosdep", glob("config/rosdep/*")),
        (f"share/{PACKAGE}/config/systemd", glob("config/systemd/*")),
        (f"share/{PACKAGE}/launch", glob("launch/*.py")),
    ],
    package_data={"baja_control": ["py.typed"], "baja_sim": ["py.typed"]},
    # What the code imports at module level (test/unit/packaging checks it against the imports
    # and package.xml). ROS packages (rclpy, launch_ros, the message packages, ...) are declared
    # in package.xml only: they come from the ROS install (or tools/requirements-ros.txt in the
    # venv) and an apt-installed ROS package has no Python distribution metadata to satisfy a
    # requirement here.
    install_requires=[
        "numpy",
        "scipy",
        "pyyaml",
        "setuptools",
        "numba",
        "mcap",
        "rosbags",
        "python-can",
        "cantools",
        "foxglove-sdk",
        "shtab",
    ],
    extras_require={
        "test": [
            "pytest",
            "pytest-timeout",
            "libfaketime",  # the car computer's clock stepped in the rehearsal (baja_sim.desk_graph.computer_clock)
            "hypothesis",
            "import-linter",
            "grimp",
            "crccheck",
            "rosdep",
            "ruff==0.17.7",
            "mypy==2.4.1",
            "types-PyYAML",
            "types-psutil",
            "types-tqdm",
            "scipy-stubs",
        ],
        # Imported only inside the functions that use them (plots, progress bars, parallel
        # sweeps, OpenCRG roads, compressed MCAP chunks).
        "tools": [
            "matplotlib",
            "psutil",
            "tqdm",
            "mcap",
            "rosbags",
            "pycrg",
            "numba",
            "dask",
            "distributed",
            "zstandard",
            "lz4",
        ],
    },
    zip_safe=True,
    maintainer="baja developers",
    maintainer_email="baja@example.org",
    description="Semi-active MR suspension control for a Baja vehicle (ROS 2 Jazzy).",
    license="Apache-2.0",
    entry_points={
        "console_scripts": ["baja = baja_sim.cli.main:main", "baja-deploy = baja_control.deploy.cli:main"]
        + [f"{name} = {target}" for name, target in NODES.items()],
    },
)
