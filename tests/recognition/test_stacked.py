"""The chain with window features: trained on made windows, one rule for the answer and its confidence, and
stored and read back unchanged; the temperatures of the product's beliefs, fitted on held-out windows, are the ones
that make them say how often they are right."""

import json

import numpy as np
import pytest

from tests.recognition.test_evaluate import made_windows
from webapp.recognition import choice, online
from webapp.recognition.labels import OPP, OWN
from webapp.recognition.model import UNDECIDED, WEIGHTS, best_weight
from webapp.recognition.stacked import TEMPERATURES, ChainWithFeatures, WindowRegression, best_temperature, tempered


@pytest.fixture(scope="module")
def fitted():
    windows = made_windows()
    examples = [(choice.TASKS["recognise"].view(w), w.label) for w in windows]
    model = choice.fit_model("chain_with_features", "recognise", examples, 4500.0, 9000.0, 6000.0)
    return model, windows


def test_it_learns_the_made_walks(fitted):
    model, windows = fitted
    assert isinstance(model, ChainWithFeatures) and model.labels == sorted([OWN, OPP])
    views = [choice.TASKS["recognise"].view(w) for w in windows]
    right = np.mean([model.classify(v)[0] == w.label for v, w in zip(views, windows, strict=True)])
    assert right > 0.9
    for v in views[:10]:
        b = model.beliefs(v)
        assert sum(b.values()) == pytest.approx(1) and all(0 <= p <= 1 for p in b.values())


def test_one_rule_gives_the_answer_and_its_confidence(fitted):
    model, windows = fitted
    model = online.from_parameters(online.parameters(model))  # a copy: the fixture's stays as trained
    model.min_belief = 0.999  # most answers fall below it
    seen = 0
    for w in windows:
        said, confidence, post = model.decide(choice.TASKS["recognise"].view(w), window=30)
        top = max(post, key=lambda k: post[k])
        assert confidence == post[top]
        if said == UNDECIDED:
            seen += 1
            assert confidence < model.min_belief
        else:
            assert said == top and confidence >= model.min_belief
    assert seen  # the threshold was reached by some and not by others


def test_the_newest_transitions_decide_online(fitted):
    model, windows = fitted
    whole = windows[0].track
    assert model.beliefs(whole, window=5) == model.beliefs(whole.slice(len(whole) - 6, len(whole)))
    assert model.beliefs(whole, window=5) != model.beliefs(whole)


def test_stored_and_read_back_unchanged(fitted):
    model, windows = fitted
    data = json.loads(json.dumps(online.parameters(model)))
    assert data["model"] == "chain_with_features"
    again = online.from_parameters(data)
    for w in windows[:12]:
        v = choice.TASKS["recognise"].view(w)
        assert again.beliefs(v) == pytest.approx(model.beliefs(v), abs=1e-12)
        assert again.classify(v)[0] == model.classify(v)[0]
    chain = online.from_parameters(online.parameters(model.chain))  # a chain is stored as one, too
    assert chain.scores(v) == pytest.approx(model.chain.scores(v))


def test_train_chooses_on_the_training_windows_and_says_why():
    trained = online.train("recognise", made_windows(), 4500.0, 9000.0, 6000.0)
    assert trained.chosen["chosen"] in choice.CANDIDATES and trained.chosen["split"] == "3 folds by player"
    assert "log loss" in trained.chosen["why"] and "fitted on those held-out windows" in trained.chosen["why"]
    # its undecided rule was read off the held-out windows, as the temperature was
    assert 0.5 <= trained.chosen["min_belief"] <= 1 and trained.model.min_belief == trained.chosen["min_belief"]
    with pytest.raises(ValueError, match="unknown candidate"):
        choice.fit_model("hmm", "recognise", [], 4500.0, 9000.0, 6000.0)
    # the stored model's beliefs are read at the temperature fitted on the held-out windows it was chosen on
    fitted_at = trained.chosen["temperature"]
    model = trained.model
    assert (model.belief_temperature if isinstance(model, WindowRegression) else model.temperature) == fitted_at
    assert online.parameters(model)["temperature"] == fitted_at


def test_a_temperature_divides_the_scores_and_is_stored(fitted):
    model, windows = fitted
    warm = online.from_parameters(online.parameters(model))
    warm.belief_temperature = 2.5
    again = online.from_parameters(json.loads(json.dumps(online.parameters(warm))))
    for w in windows[:12]:
        v = choice.TASKS["recognise"].view(w)
        cold = np.array([[model.beliefs(v)[k] for k in model.labels]])
        want = tempered(cold, 2.5)[0]
        assert [again.beliefs(v)[k] for k in model.labels] == pytest.approx(want, abs=1e-9)
        assert max(again.beliefs(v).values()) <= max(model.beliefs(v).values()) + 1e-12  # warmer: less sure


def _sampled(rng: np.random.Generator, scores: np.ndarray, temperature: float) -> np.ndarray:
    """Labels drawn from softmax(scores / temperature), one per row."""
    p = tempered(np.exp(scores - scores.max(axis=1, keepdims=True)), temperature)
    return np.array([rng.choice(p.shape[1], p=row) for row in p])


@pytest.mark.parametrize("truth_at", [0.5, 2.0, 5.0])
def test_the_fitted_temperature_is_the_one_the_answers_came_from(truth_at):
    """Beliefs softmax(s) whose true answers were drawn at softmax(s / T): the held-out fit finds T (within the
    grid's step), whether the beliefs were too sure (T > 1) or too shy (T < 1)."""
    rng = np.random.default_rng(7)
    scores = rng.normal(0.0, 3.0, size=(6000, 3))
    truth = _sampled(rng, scores, truth_at)
    beliefs = tempered(np.exp(scores - scores.max(axis=1, keepdims=True)), 1.0)  # softmax(s)
    found = best_temperature(beliefs, truth)
    step = TEMPERATURES[1] / TEMPERATURES[0]
    assert truth_at / step**2 <= found <= truth_at * step**2


@pytest.mark.parametrize("truth_at", [0.01, 0.1, 0.5])
def test_the_chains_fitted_weight_is_the_one_the_answers_came_from(truth_at):
    """The chain's beliefs weigh its log posterior (log-likelihood and log prior): answers drawn at a known weight
    give that weight back (within the grid's step)."""
    rng = np.random.default_rng(11)
    ll = rng.normal(0.0, 20.0, size=(6000, 2))
    prior = np.broadcast_to(np.log([0.3, 0.7]), ll.shape)
    truth = _sampled(rng, truth_at * (ll + prior), 1.0)
    found = best_weight(ll, prior, truth)
    step = WEIGHTS[1] / WEIGHTS[0]
    assert truth_at / step**2 <= found <= truth_at * step**2


def test_the_window_regression_learns_and_is_stored_and_read_back():
    windows = made_windows()
    examples = [(choice.TASKS["recognise"].view(w), w.label) for w in windows]
    model = choice.fit_model("window_regression", "recognise", examples, 4500.0, 9000.0, 6000.0, {"c": 1.0})
    assert type(model) is WindowRegression and model.c == 1.0 and model.kind == "heading"
    views = [choice.TASKS["recognise"].view(w) for w in windows]
    assert np.mean([model.decide(v, len(v))[0] == w.label for v, w in zip(views, windows, strict=True)]) > 0.9
    data = json.loads(json.dumps(online.parameters(model)))
    assert data["model"] == "window_regression" and "chain" not in data
    again = online.from_parameters(data)
    assert type(again) is WindowRegression and again.grid == model.grid and again.context == ()
    for v in views[:12]:
        assert again.beliefs(v) == pytest.approx(model.beliefs(v), abs=1e-12)


def test_a_chain_with_features_stored_before_the_field_was_stored_reads_back(fitted):
    """Rows written before the regression alone was a candidate hold no field of their own: it is their chain's."""
    model, windows = fitted
    data = json.loads(json.dumps(online.parameters(model)))
    del data["goal_x"], data["grid"]
    again = online.from_parameters(data)
    assert isinstance(again, ChainWithFeatures) and again.grid == model.grid and again.goal_x == model.goal_x
    v = choice.TASKS["recognise"].view(windows[0])
    assert again.beliefs(v) == pytest.approx(model.beliefs(v), abs=1e-12)
