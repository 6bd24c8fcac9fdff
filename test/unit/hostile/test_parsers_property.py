"""Property: any input to the parameter-file and channel-map parsers (random text, random
YAML structures, random bytes, alias-heavy documents) gives a result or one of the project's
errors, never another exception, within a deadline and a bounded memory peak."""

from __future__ import annotations

import os
import tempfile
import tracemalloc
from datetime import timedelta
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from baja_control.errors import BajaError

REPO = Path(__file__).resolve().parents[3]
#: Peak Python allocation allowed for one parse [bytes]: a small document needs far less.
MAX_PEAK = 64 * 1024 * 1024
SETTINGS = settings(
    max_examples=int(os.environ.get("BAJA_HYPOTHESIS_EXAMPLES", "150")),
    deadline=timedelta(seconds=5),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)

NODES = ("damper_controller", "system_controller", "vehicle_simulator", "sensor_emulator", "recorder")


def _params_classes():
    from baja_control.params.registry import params_class

    return {n: params_class(n) for n in NODES}


CLASSES = _params_classes()


def _write(data: bytes) -> str:
    fd, path = tempfile.mkstemp(suffix=".yaml", prefix="hyp-")
    with os.fdopen(fd, "wb") as fh:
        fh.write(data)
    return path


def _bounded(call, data: bytes):
    """Run ``call(path)`` on ``data`` written to a file: a result or a BajaError, bounded peak."""
    path = _write(data)
    tracemalloc.start()
    try:
        return call(path)
    except BajaError as exc:
        assert len(str(exc)) < 2000  # one line naming the problem, never an expanded value
        return exc
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        os.unlink(path)
        assert peak < MAX_PEAK


def _load_all_nodes(path: str):
    from baja_control.params import load_params, read_yaml
    from baja_control.params.registry import check_sections

    out = []
    try:
        check_sections(read_yaml(path), path)
    except BajaError:
        pass
    for node, cls in CLASSES.items():
        try:
            out.append(load_params(path, cls, node))
        except BajaError:
            pass
    return out


def _load_map(path: str):
    from baja_sim.bag.channel_map import load_channel_map

    return load_channel_map(path)


scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.integers(min_value=-(10**400), max_value=10**400),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=20),
)
structures = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5), st.dictionaries(st.one_of(st.text(max_size=12), st.integers()), inner, max_size=5)
    ),
    max_leaves=30,
)


def _dump(doc) -> bytes:
    return yaml.safe_dump(doc, allow_unicode=True).encode("utf-8")


@st.composite
def alias_documents(draw) -> str:
    """Layers of anchors, each a list repeating the previous one ``width`` times."""
    levels = draw(st.integers(1, 12))
    width = draw(st.integers(1, 12))
    lines = [f"a0: &a0 [{draw(st.sampled_from(['x', '1', '1.0', '{k: v}']))}]"]
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * width)}]")
    where = draw(
        st.sampled_from(
            [
                "/damper_controller:\n  ros__parameters:\n    watchdog: *a{n}\n",
                "/damper_controller:\n  ros__parameters:\n    bogus: *a{n}\n",
                "channel_map:\n  name: *a{n}\n  columns: *a{n}\n  sample_rate_hz: 100.0\n",
            ]
        )
    )
    return "\n".join(lines) + "\n" + where.format(n=levels - 1)


def _section(node: str, body) -> dict:
    return {f"/{node}": {"ros__parameters": body}}


def _mutated_config(draw_leaf, doc, path):
    """``doc`` with the leaf at ``path`` (a list of keys) replaced by a random value."""
    node = doc
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = draw_leaf
    return doc


def _leaf_paths(doc, prefix=()):
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _leaf_paths(v, (*prefix, k))
    else:
        yield prefix


CONFIGS = {p.name: yaml.safe_load(p.read_text()) for p in sorted((REPO / "config").glob("*.yaml"))}
CONFIGS["seed_edaq.yaml"] = yaml.safe_load((REPO / "config" / "channels" / "seed_edaq.yaml").read_text())
LEAVES = [(name, path) for name, doc in CONFIGS.items() for path in _leaf_paths(doc)]


@SETTINGS
@given(st.text(max_size=400))
def test_random_text(text: str) -> None:
    _bounded(_load_all_nodes, text.encode("utf-8", "surrogatepass"))
    _bounded(_load_map, text.encode("utf-8", "surrogatepass"))


@SETTINGS
@given(st.binary(max_size=400))
def test_random_bytes(data: bytes) -> None:
    _bounded(_load_all_nodes, data)
    _bounded(_load_map, data)


@SETTINGS
@given(st.sampled_from(NODES), structures)
def test_random_structures_in_a_node_section(node: str, body) -> None:
    _bounded(_load_all_nodes, _dump(_section(node, body)))


@SETTINGS
@given(structures)
def test_random_structures_as_a_channel_map(body) -> None:
    _bounded(_load_map, _dump({"channel_map": body}))
    _bounded(_load_map, _dump(body))


@SETTINGS
@given(st.sampled_from(LEAVES), structures)
def test_shipped_files_with_one_value_replaced(leaf, value) -> None:
    import copy

    name, path = leaf
    doc = _mutated_config(value, copy.deepcopy(CONFIGS[name]), list(path))
    _bounded(_load_map if name == "seed_edaq.yaml" else _load_all_nodes, _dump(doc))


@SETTINGS
@given(alias_documents())
def test_alias_heavy_documents(text: str) -> None:
    _bounded(_load_all_nodes, text.encode())
    _bounded(_load_map, text.encode())
