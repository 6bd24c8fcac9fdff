"""Every package the code imports at run time is declared where an installer looks.

Scans the imports of baja_control/, baja_sim/ and launch/ (the installed code) and checks
each one that is neither the standard library nor the project itself against
package.xml (rosdep installs from it) and, for PyPI libraries, setup.py (pip installs from
it: module-level imports in install_requires, imports inside functions there or in an
extra). An import missing from the table below fails with the name and the file, so a new
dependency cannot be added without declaring it.
"""

from __future__ import annotations

import ast
import re
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[3]
SCANNED = ("baja_control", "baja_sim", "launch")
# baja_common: the launch files' shared module, installed beside them (share/baja/launch).
OWN = {"baja_control", "baja_sim", "baja_msgs", "baja_common"}

#: import name -> (rosdep key in package.xml, PyPI distribution in setup.py)
PYPI: dict[str, tuple[str, str]] = {
    "numpy": ("python3-numpy", "numpy"),
    "scipy": ("python3-scipy", "scipy"),
    "yaml": ("python3-yaml", "pyyaml"),
    "numba": ("python3-numba", "numba"),
    "can": ("python3-can", "python-can"),
    "cantools": ("python3-cantools-pip", "cantools"),
    "rosbags": ("python3-rosbags-pip", "rosbags"),
    "mcap": ("python3-mcap-pip", "mcap"),
    "shtab": ("python3-shtab-pip", "shtab"),
    "setuptools": ("python3-setuptools", "setuptools"),
    "matplotlib": ("python3-matplotlib", "matplotlib"),
    "tqdm": ("python3-tqdm", "tqdm"),
    "dask": ("python3-dask-distributed-pip", "dask"),
    "distributed": ("python3-dask-distributed-pip", "distributed"),
    "zstandard": ("python3-zstandard-pip", "zstandard"),
    "lz4": ("python3-lz4-pip", "lz4"),
    "pycrg": ("python3-pycrg-pip", "pycrg"),
    "foxglove": ("python3-foxglove-sdk-pip", "foxglove-sdk"),
    "libfaketime": ("python3-libfaketime-pip", "libfaketime"),
}

#: ROS packages (import name = package name): package.xml only, see the comment in setup.py.
ROS = {
    "rclpy",
    "std_msgs",
    "sensor_msgs",
    "geometry_msgs",
    "diagnostic_msgs",
    "rosgraph_msgs",
    "builtin_interfaces",
    "rcl_interfaces",
    "lifecycle_msgs",
    "ament_index_python",
    "launch",
    "launch_ros",
}


@dataclass(frozen=True)
class Import:
    module: str  # top-level name
    where: str  # file:line
    module_level: bool  # executed on import of the file (not inside a function, not TYPE_CHECKING)


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST, rel: str) -> list[Import]:
    found: list[Import] = []

    def visit(node: ast.AST, module_level: bool) -> None:
        for child in ast.iter_child_nodes(node):
            level = module_level
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                level = False
            elif isinstance(child, ast.If) and _is_type_checking(child):
                continue  # never executed at run time
            if isinstance(child, ast.Import):
                found.extend(Import(a.name.split(".")[0], f"{rel}:{child.lineno}", level) for a in child.names)
            elif isinstance(child, ast.ImportFrom) and child.level == 0 and child.module:
                found.append(Import(child.module.split(".")[0], f"{rel}:{child.lineno}", level))
            visit(child, level)

    visit(tree, True)
    return found


def scanned_imports() -> list[Import]:
    out: list[Import] = []
    for top in SCANNED:
        for path in sorted((REPO / top).rglob("*.py")):
            rel = str(path.relative_to(REPO))
            out.extend(_imports(ast.parse(path.read_text(), filename=rel), rel))
    return out


def third_party(imports: list[Import]) -> list[Import]:
    return [
        i
        for i in imports
        if i.module not in sys.stdlib_module_names and i.module not in OWN and i.module != "__future__"
    ]


def package_xml_keys(path: Path) -> dict[str, set[str]]:
    root = ET.parse(path).getroot()
    keys: dict[str, set[str]] = {}
    for tag in ("depend", "exec_depend", "build_depend", "test_depend", "buildtool_depend", "build_export_depend"):
        keys[tag] = {(e.text or "").strip() for e in root.findall(tag)}
    return keys


def runtime_keys(path: Path) -> set[str]:
    k = package_xml_keys(path)
    return k["depend"] | k["exec_depend"]


def setup_requirements() -> tuple[set[str], dict[str, set[str]]]:
    """(install_requires, extras) of setup.py, read from its AST (no setuptools run)."""
    tree = ast.parse((REPO / "setup.py").read_text())
    call = next(n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", "") == "setup")
    kw = {k.arg: k.value for k in call.keywords}

    def names(node: ast.AST) -> set[str]:
        value = ast.literal_eval(node)
        return {re.split(r"[<>=!~\[; ]", v, maxsplit=1)[0].lower() for v in value}

    extras_node = kw["extras_require"]
    assert isinstance(extras_node, ast.Dict)
    extras = {ast.literal_eval(k): names(v) for k, v in zip(extras_node.keys, extras_node.values) if k is not None}
    return names(kw["install_requires"]), extras


def test_the_scan_sees_the_known_imports() -> None:
    # The scanner itself: it must find what is known to be there, at the right level.
    imports = third_party(scanned_imports())
    mods = {(i.module, i.module_level) for i in imports}
    assert ("numba", True) in mods and ("rclpy", True) in mods and ("launch_ros", True) in mods
    assert ("pycrg", False) in mods  # imported inside read_crg_tracks only


def test_the_scanner_classifies_levels() -> None:
    src = (
        "import numpy\nfrom typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import tqdm\n"
        "try:\n    import scipy.signal\nexcept ImportError:\n    pass\n"
        "def f():\n    import cantools\n    from mcap.reader import x\n"
    )
    got = {(i.module, i.module_level) for i in _imports(ast.parse(src), "x.py")}
    assert got == {("numpy", True), ("typing", True), ("scipy", True), ("cantools", False), ("mcap", False)}


def test_every_import_is_known_to_the_table() -> None:
    unknown = sorted(
        {
            f"{i.module} ({i.where})"
            for i in third_party(scanned_imports())
            if i.module not in PYPI and i.module not in ROS
        }
    )
    assert not unknown, (
        f"undeclared imports: {unknown}; declare each in package.xml (and setup.py for a PyPI "
        "library) and add it to the table in this test"
    )


@pytest.mark.parametrize("pkg", ["package.xml"])
def test_every_import_is_in_package_xml(pkg: str) -> None:
    declared = runtime_keys(REPO / pkg)
    missing = []
    for i in third_party(scanned_imports()):
        key = i.module if i.module in ROS else PYPI.get(i.module, (i.module, ""))[0]
        if key not in declared:
            missing.append(f"{key} (import {i.module} at {i.where})")
    assert not sorted(set(missing)), f"{pkg} lacks exec_depend: {sorted(set(missing))}"
    assert "baja_msgs" in declared


def test_every_pypi_import_is_in_setup_py() -> None:
    required, extras = setup_requirements()
    optional = set().union(*extras.values())
    problems = set()
    for i in third_party(scanned_imports()):
        if i.module in ROS:
            continue
        dist = PYPI.get(i.module, ("", i.module))[1]
        if i.module_level and dist not in required:
            problems.add(f"{dist}: imported at module level ({i.where}) but not in install_requires")
        elif not i.module_level and dist not in required | optional:
            problems.add(f"{dist}: imported in a function ({i.where}) but in neither install_requires nor an extra")
    assert not problems, sorted(problems)


def test_ros_packages_are_not_pip_requirements() -> None:
    # An apt-installed rclpy has no distribution metadata: a requirement on it would fail there.
    required, _ = setup_requirements()
    assert not required & {r.replace("_", "-") for r in ROS} and not required & ROS


def test_no_declared_runtime_key_is_unused() -> None:
    # A key in package.xml that nothing imports is either stale or belongs to the table.
    used = {PYPI[m][0] for m in PYPI} | ROS | {"baja_msgs", "ros2launch"}  # ros2launch: `ros2 launch` itself
    stale = runtime_keys(REPO / "package.xml") - used
    assert not stale, f"package.xml declares keys nothing imports: {sorted(stale)}"


def test_pip_keys_without_a_ros_database_entry_are_defined_locally() -> None:
    """Keys named *-pip that the ROS database lacks are in config/rosdep/baja.yaml, with the
    PyPI distribution that setup.py names (rosdep installs the same thing pip would)."""
    local = yaml.safe_load((REPO / "config" / "rosdep" / "baja.yaml").read_text())
    required, extras = setup_requirements()
    pypi = required | set().union(*extras.values())
    in_ros_database = {"python3-rosbags-pip", "python3-cantools-pip"}  # ros/rosdistro rosdep/python.yaml
    for key in runtime_keys(REPO / "package.xml"):
        if not key.endswith("-pip") or key in in_ros_database:
            continue
        assert key in local, f"{key}: not defined in config/rosdep/baja.yaml"
        for os_name in ("ubuntu", "debian"):
            pkgs = local[key][os_name]["pip"]["packages"]
            names = {re.split(r"[\[<>=]", p, maxsplit=1)[0].lower() for p in pkgs}
            assert names <= pypi, f"{key} ({os_name}) installs {names}, not all in setup.py"
