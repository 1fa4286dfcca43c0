"""Property-based fuzzing of the scenario and body-model loaders: bad input is an InputError, never a
crash."""

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from body.model import load_model
from common.errors import InputError
from cosim.scenario import load_scenario
from tests.cosim.conftest import ROOT

VALID = yaml.safe_load((ROOT / "scenarios" / "single_muscle.yaml").read_text())
MODEL = yaml.safe_load((ROOT / "body" / "models" / "forearm.yaml").read_text())

leaves = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True),
    st.text(max_size=12),
    st.lists(st.floats(-1e3, 1e3), max_size=4),
)
values = st.recursive(
    leaves,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=8), inner, max_size=3)
    ),
    max_leaves=8,
)


def paths_of(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from paths_of(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from paths_of(v, prefix + (i,))


def mutate(doc, path, value):
    import copy

    doc = copy.deepcopy(doc)
    if not path:
        return value
    node = doc
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value
    return doc


def check(loader, tmp_path, doc_or_text, name):
    f = tmp_path / name
    f.write_text(doc_or_text if isinstance(doc_or_text, str) else yaml.safe_dump(doc_or_text))
    try:
        loader(f)
    except InputError as e:
        assert "\n" not in str(e) and str(f) in str(e)


SETTINGS = settings(  # derandomized: the same examples every run
    max_examples=120,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)


@SETTINGS
@given(data=st.data(), value=values)
def test_scenario_field_mutations(tmp_path, data, value):
    VALID["body"]["model"] = str(ROOT / "body" / "models" / "forearm.yaml")
    path = data.draw(st.sampled_from(list(paths_of(VALID))))
    check(load_scenario, tmp_path, mutate(VALID, path, value), "s.yaml")


@SETTINGS
@given(data=st.data(), value=values)
def test_model_field_mutations(tmp_path, data, value):
    path = data.draw(st.sampled_from(list(paths_of(MODEL))))
    check(load_model, tmp_path, mutate(MODEL, path, value), "m.yaml")


@SETTINGS
@given(text=st.text(max_size=200))
def test_arbitrary_text(tmp_path, text):
    check(load_scenario, tmp_path, text, "t.yaml")
    check(load_model, tmp_path, text, "u.yaml")
