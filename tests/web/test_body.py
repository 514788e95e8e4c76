"""A body read as plain rows (json_rows) is the model's body: the same values and defaults when it is valid, the
same errors (kind and place) when it is not, for any JSON a client may send."""

import json

import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from pydantic import BaseModel, TypeAdapter, ValidationError, model_validator

from webapp.models import EventBatch, PoseBatch
from webapp.web.body import plain_shape

numbers = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False, width=32),
    st.integers(-(10**6), 10**6),
    st.just(-1.0),
    st.sampled_from(["nan", "1.5", "x"]),
)
pose = st.fixed_dictionaries(
    {
        "agent": st.sampled_from(["b1", "o3", "", "b1234", 7]),
        "t": numbers,
        "x": numbers,
        "y": numbers,
        "theta": numbers,
    },
    optional={
        "fallen": st.sampled_from([True, False, "yes", 0]),
        "playing": st.sampled_from([True, None, "no"]),
        "ball_age": numbers,
        "ball_x": st.one_of(st.none(), numbers),
        "extra": st.just(1),
    },
)
bodies = st.one_of(
    st.fixed_dictionaries({"poses": st.lists(pose, max_size=4)}, optional={"more": st.just(True)}),
    st.just([]),
    st.just({"poses": "none"}),
)


def _outcome(validate, raw: bytes):
    try:
        return "ok", validate(raw)
    except ValidationError as exc:
        # a row that is no object: "a valid dictionary" for both, the model adding "or instance of PoseCreate"
        return "refused", [("dict_type" if e["type"] == "model_type" else e["type"], e["loc"]) for e in exc.errors()]


@settings(max_examples=300, deadline=None)
@given(bodies)
def test_plain_rows_answer_as_the_model_does(body):
    raw = json.dumps(body).encode()
    model_kind, model_answer = _outcome(PoseBatch.model_validate_json, raw)
    event(model_kind)
    rows_kind, rows_answer = _outcome(TypeAdapter(plain_shape(PoseBatch)).validate_json, raw)
    assert rows_kind == model_kind
    if model_kind == "ok":
        assert rows_answer == model_answer.model_dump()
    else:
        assert rows_answer == model_answer


def test_every_field_is_present_in_a_plain_row_with_its_default():
    rows = TypeAdapter(plain_shape(PoseBatch)).validate_json(
        b'{"poses": [{"agent": "b1", "t": 1, "x": 0, "y": 0, "theta": 0}]}'
    )
    assert rows["poses"][0] == {
        "agent": "b1",
        "t": 1.0,
        "x": 0.0,
        "y": 0.0,
        "theta": 0.0,
        "fallen": False,
        "playing": None,
        "ball_age": None,
        "ball_x": None,
        "ball_y": None,
    }
    assert plain_shape(EventBatch) is plain_shape(EventBatch)  # derived once per model


def test_a_model_that_checks_in_python_has_no_plain_shape():
    class Checked(BaseModel):
        a: int

        @model_validator(mode="after")
        def positive(self):
            return self

    with pytest.raises(TypeError, match="checks in Python"):
        plain_shape(Checked)
