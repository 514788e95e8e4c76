"""The evaluation: the whole report on made windows, the command on the real first half and on the SkillCorner
match, and the report page in a real browser."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from webapp.demo import REAL_DATA
from webapp.recognition import choice
from webapp.recognition import evaluate as ev
from webapp.recognition import report as pages
from webapp.recognition.labels import OPP, OWN, Window
from webapp.recognition.tracks import resample

CSV = REAL_DATA  # the shipped half (webapp/demo_data), byte for byte the shared data's once decompressed
EXE = str(Path(sys.executable).with_name("touchline"))


def made_windows(n_robots=10, per_robot=6, every_s=0.0):
    """Windows of robots walking one way or the other, with noise, and 5 s of walking the same way before; a
    robot's k-th window starts k * `every_s` later."""
    rng = np.random.default_rng(1)
    out = []
    for r in range(n_robots):
        for k in range(per_robot):
            sign = 1 if (r + k) % 3 else -1
            t = np.arange(0, 15.01, 0.5) + k * every_s
            x = -sign * 2500 + sign * 300 * (t - k * every_s) + rng.normal(0, 40, len(t))
            track = resample(
                f"m:b{r + 2}", t, x, np.full(len(t), 300.0 * (k % 3)), np.full(len(t), 0 if sign > 0 else np.pi)
            )[0]
            before, window = track.slice(0, 18), track.slice(17, 17 + 34)
            out.append(Window(track.agent, window, OPP if sign > 0 else OWN, float(window.t[0]), before))
    return out


@pytest.fixture(scope="module")
def made_report():
    return ev.run("recognise", made_windows(), 4500.0, 9000.0, 6000.0, folds=5)


def test_the_report_holds_every_split_model_and_goal(made_report):
    r = made_report
    assert r["classes"] == [OWN, OPP] and r["headline"] == "5-fold by player" and r["thesis"] == ev.THESIS
    split = r["splits"]["80/20 by player"]
    assert set(split["test_players"]).isdisjoint(split["train_players"])
    for name in (
        "touchline",
        "markov_chain",
        "markov_chain_thesis",
        "naive_floor",
        "gaussian_hmm",
        "logistic_regression",
    ):
        m = r["splits"]["5-fold by player"]["models"][name]
        assert m["n"] == r["windows"]  # every window tested exactly once over the folds
        assert sum(map(sum, m["confusion"]["counts"])) == m["n"]
    assert len(r["splits"]["5-fold by player"]["per_fold_macro_f1"]["markov_chain"]) == 5
    # each fold chose the product's model on its own training windows, and says on what figures
    chosen = r["splits"]["5-fold by player"]["chosen"]
    assert len(chosen) == 5 and all(c["chosen"] in choice.CANDIDATES and "log loss" in c["why"] for c in chosen)
    simplest = choice.candidates([OWN, OPP])[0]
    for c in chosen:  # a later candidate is chosen only for a clear gain; here the chain is all but perfect
        assert c["log_loss"]["markov_chain"] < 0.1
        assert c["chosen"] == "markov_chain" != simplest and c["gain"] >= choice.CLEAR_GAIN
    # clean, separable walks: the chain is right on nearly all of them
    assert r["splits"]["5-fold by player"]["models"]["markov_chain"]["classes"][OPP]["precision"] > 0.9
    curve = split["seen_curve"]
    assert [row["share"] for row in curve] == list(choice.TASKS["recognise"].curve)
    goals = [g["what"] for g in r["goals"]]
    assert goals[:3] == ["GoToOwnGoal precision", "GoToOppGoal precision", "macro-F1"]
    assert goals[3].startswith("macro-F1 ahead of every peer") and goals[4] == "undecided share"
    assert goals[5].startswith("calibration error (ECE)")
    assert r["goals"][5]["value"] == r["splits"]["5-fold by player"]["calibration"]["ece"]
    for g in r["goals"]:  # each goal's verdict is its value against its target, by its rule
        held = {">": g["value"] > g["target"], ">=": g["value"] >= g["target"], "<=": g["value"] <= g["target"]}
        assert g["met"] is held[g["rule"]], g
    json.dumps(r)  # JSON as it is


def test_the_answers_are_told_by_how_far_the_robot_moved_in_the_view(made_report):
    still = resample("m:b2", np.arange(0, 3.01, 0.5), np.full(7, -1000.0), np.zeros(7), np.zeros(7))[0]
    walking = resample(
        "m:b3", np.arange(0, 3.01, 0.5), -1000.0 + 300 * np.arange(0, 3.01, 0.5), np.zeros(7), np.zeros(7)
    )[0]
    assert ev.moved(still, 4500.0) == pytest.approx(0.0, abs=1e-6)
    assert ev.moved(walking, 4500.0) == pytest.approx(900.0, abs=1.0)  # straight at the opponent goal: 900 mm nearer
    bands = ev.by_movement(
        [OWN, OPP, OPP, OWN],
        [20.0, 100.0, 400.0, 5000.0],
        {"touchline": [OWN, OWN, OPP, "undecided"], "naive_floor": [OPP, OPP, OPP, OWN]},
        [OWN, OWN, OPP, OPP],
        [0.6, 0.7, 0.9, 0.5],
        [OWN, OPP],
    )
    assert [(b["low"], b["high"], b["windows"]) for b in bands] == [
        (0.0, 150.0, 2),
        (300.0, 600.0, 1),
        (600.0, None, 1),
    ]
    assert bands[0]["models"]["touchline"][OWN] == {"said": 2, "right": 1}
    assert bands[0]["models"]["naive_floor"][OPP] == {"said": 2, "right": 1}
    assert bands[2]["models"]["touchline"]["undecided"] == 1 and bands[2]["right"] == 0.0
    assert bands[0]["confidence"] == pytest.approx(0.65) and bands[0]["share"] == 0.5
    # on the report: the bands hold every test window once, and their answers are the split's confusion matrix
    for name in ("80/20 by player", "5-fold by player"):
        split = made_report["splits"][name]
        assert sum(b["windows"] for b in split["by_movement"]) == split["models"]["touchline"]["n"]
        for model in ("touchline", "naive_floor"):
            m = split["models"][model]
            for i, c in enumerate(m["confusion"]["rows"]):
                right = sum(b["models"][model][c]["right"] for b in split["by_movement"])
                said = sum(b["models"][model][c]["said"] for b in split["by_movement"])
                assert right == m["confusion"]["counts"][i][i]
                assert said == sum(row[m["confusion"]["columns"].index(c)] for row in m["confusion"]["counts"])


def test_the_confidence_is_calibrated_and_measured(made_report):
    cal = made_report["splits"]["5-fold by player"]["calibration"]
    assert sum(b["n"] for b in cal["bins"]) == made_report["windows"] and 0 <= cal["ece"] <= 1
    assert all(b["low"] <= b["confidence"] <= b["high"] for b in cal["bins"])
    assert ev.calibration(["a", "a", "b", "b"], ["a", "b", "b", "b"], [1.0, 1.0, 1.0, 1.0])["ece"] == pytest.approx(
        0.25
    )
    windows = made_windows()
    model = choice.chain_for("recognise", 4500.0, 9000.0, 6000.0).fit(
        [(choice.TASKS["recognise"].view(w), w.label) for w in windows]
    )
    examples = [(choice.TASKS["recognise"].view(w), w.label) for w in windows]
    weight = model.fit_temperature(examples)
    assert 0 < weight <= 1 and model.temperature == weight


def test_the_margin_is_set_on_training_windows_only(made_report):
    for split in made_report["splits"].values():
        assert split["margins"] and split["undecided_below"] >= 0
    model = choice.chain_for("recognise", 4500.0, 9000.0, 6000.0)
    windows = made_windows()
    model.fit([(choice.TASKS["recognise"].view(w), w.label) for w in windows])
    margin = choice.calibrate_margin(model, [choice.TASKS["recognise"].view(w) for w in windows], share=0.2)
    undecided = np.mean([model.classify(choice.TASKS["recognise"].view(w))[0] == "undecided" for w in windows])
    assert margin > 0 and undecided == pytest.approx(0.2, abs=0.05)


def test_anticipate_sees_only_the_time_before(made_report):
    task = choice.TASKS["anticipate"]
    w = made_windows()[0]
    view = task.view(w)
    assert view.t[-1] <= w.track.t[0] + 1e-9 and len(view) == len(w.before)
    assert task.view(w, 0.4).t[-1] == view.t[-1] and len(task.view(w, 0.4)) < len(view)  # the newest part


def test_the_page_and_the_summary(made_report):
    html = pages.render(made_report)
    assert html.count("<svg") == 7 + 6  # the k-fold split has no seen curve
    assert '<h2 id="goals">Goals</h2>' in html and "undecided" in html
    assert html.count('class="meta chosen"') == 1 + 5  # which model each split's product is, and why
    assert html.count('<table class="by-movement">') == 2  # each split's answers by how far the robot moved
    text = pages.summary(made_report)
    assert "macro-F1" in text and "goals:" in text and "(5-fold by player)" in text
    for band in made_report["splits"]["5-fold by player"]["by_movement"]:
        assert f"5-fold by player   {pages.band_name(band)}: {band['windows']} windows" in text
    assert pages.band_name({"low": 600.0, "high": None}) == "moved 600 mm or more in the view"


def test_recognise_and_anticipate_on_the_real_first_half(tmp_path):
    for task in ("recognise", "anticipate"):
        out = subprocess.run(
            [EXE, "recognition", "evaluate", "--task", task, "--train", str(CSV), "--json", "--report", str(tmp_path)],
            capture_output=True,
            text=True,
            check=True,
        )
        report = json.loads(out.stdout)
        assert "evaluating: fold 5/5" in out.stderr  # progress
        assert report["players"] >= 10 and report["windows"] > 500
        folds = report["splits"]["5-fold by player"]["models"]
        opp_share = folds["markov_chain"]["classes"][OPP]["support"] / folds["markov_chain"]["n"]
        for name in ("markov_chain", "markov_chain_thesis", "naive_floor", "gaussian_hmm", "logistic_regression"):
            # better than chance: a model that says GoToOppGoal at random is right as often as the class occurs
            assert folds[name]["classes"][OPP]["precision"] > opp_share, name
        assert folds["markov_chain"]["undecided"] <= 0.10
        assert (tmp_path / f"recognition-{task}.json").exists() and (tmp_path / f"recognition-{task}.html").exists()
    recognise = json.loads((tmp_path / "recognition-recognise.json").read_text())
    folds = recognise["splits"]["5-fold by player"]["models"]
    # the product's chain improves on the thesis's chain on the same folds (GoToOwnGoal precision 0.80 there)
    assert (
        folds["markov_chain"]["classes"][OWN]["precision"] > folds["markov_chain_thesis"]["classes"][OWN]["precision"]
    )
    # the product's GoToOwnGoal answers are wrong most often where the robot hardly moved in the 3 s it was seen
    bands = recognise["splits"]["5-fold by player"]["by_movement"]
    own = [b["models"]["touchline"][OWN] for b in bands]
    share_wrong = [1 - o["right"] / o["said"] for o in own]
    assert bands[0]["high"] == ev.MOVED_MM[0] and share_wrong[0] == max(share_wrong) > 0


def test_roles_on_the_real_first_half(tmp_path):
    out = subprocess.run(
        [EXE, "recognition", "evaluate", "--task", "role", "--train", str(CSV), "--json", "--report", str(tmp_path)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    report = json.loads(out)
    assert (
        report["classes"] == ["goalkeeper", "field-player"] and report["players"] == 12
    )  # the parked substitutes left out
    folds = report["splits"]["5-fold by player"]["models"]
    assert set(folds) == {
        "touchline",
        "markov_chain",
        "goal_distance",
        "naive_floor",
        "gaussian_hmm",
        "logistic_regression",
    }
    assert folds["goal_distance"]["classes"]["goalkeeper"]["recall"] > 0.9  # finds most goalkeeper windows
    assert [g["what"] for g in report["goals"]][:2] == ["goalkeeper recall", "goalkeeper precision"]
    # a goalkeeper is the one of its team who comes back nearest its goal: every fold keeps the keeper rule (by
    # time where it holds one keeper, by the lowest log loss where it holds both), which carries over from one
    # team's keeper to the other's where the regressions do not
    chosen = report["splits"]["5-fold by player"]["chosen"]
    assert all(c["chosen"] == "keeper_rule" for c in chosen)
    across = [c for c in chosen if c["split"] != choice.BY_TIME]
    assert across and all(min(c["log_loss"], key=c["log_loss"].get) == "keeper_rule" for c in across)
    gk = {name: folds[name]["classes"]["goalkeeper"] for name in ("touchline", "markov_chain")}
    assert gk["touchline"]["precision"] >= 0.95 and gk["touchline"]["recall"] >= 0.95, gk
    # one half: also split by time, the test windows all after the training ones
    by_time = report["splits"][choice.TIME_SPLIT]
    assert by_time["models"]["touchline"]["n"] > 100
    assert {g["split"] for g in report["goals"]} == {"5-fold by player", choice.TIME_SPLIT}


def test_skillcorner_roles_through_kloppy(tmp_path):
    kloppy = pytest.importorskip("kloppy")
    if not (Path(kloppy.__file__).parent / "tests" / "files" / "skillcorner_structured_data.json").exists():
        pytest.skip("kloppy's SkillCorner sample is absent")
    out = subprocess.run(
        [
            EXE,
            "recognition",
            "evaluate",
            "--task",
            "role",
            "--train",
            "kloppy:skillcorner",
            "--frames",
            "6000",
            "--folds",
            "3",
            "--json",
            "--report",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    report = json.loads(out)
    assert (
        set(report["classes"]) <= {"goalkeeper", "defender", "midfielder", "attacker"} and len(report["classes"]) >= 3
    )
    folds = report["splits"]["3-fold by player"]["models"]
    assert "goal_distance" not in folds and folds["markov_chain"]["macro_f1"] > folds["naive_floor"]["macro_f1"]
    assert report["goals"][0]["what"].startswith("macro-F1 ahead of every peer by 0.02")


def test_clear_errors_for_missing_or_useless_recordings(tmp_path):
    r = subprocess.run(
        [EXE, "recognition", "evaluate", "--train", str(tmp_path / "none.csv")], capture_output=True, text=True
    )
    assert r.returncode == 2 and "no such file" in r.stderr
    empty = tmp_path / "empty.csv"
    empty.write_text("playing,team,player,fallen,x,y,theta,ballage,ballx,bally,secsremaining,goodego\n")
    r = subprocess.run(
        [EXE, "recognition", "evaluate", "--train", str(empty), "--report", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "a recording cannot be read: it has no status message" in r.stderr
    assert "Traceback" not in r.stderr


@pytest.mark.browser
def test_the_report_page_in_a_browser(browser, made_report, tmp_path):
    path = tmp_path / "recognition-recognise.html"
    path.write_text(pages.render(made_report))
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    page.goto(path.as_uri())
    assert page.title() == "Touchline · recognition evaluation · recognise"
    charts = page.locator("svg.chart")
    assert charts.count() == 13
    box = charts.first.bounding_box()
    assert box and box["width"] > 300 and box["height"] > 100  # drawn, at a readable size
    # the goals: each behaviour's precision, macro-F1, ahead of the peers, the undecided share, the calibration
    assert page.locator("#goals + table tbody tr").count() == 6
    assert page.locator("table.confusion").count() == 2 * 6  # per split: the product and five others
    assert page.locator("table.by-movement").count() == 2
    assert page.locator("table.by-movement tbody tr").count() == sum(
        len(s["by_movement"]) for s in made_report["splits"].values()
    )
    bars = page.locator("svg.chart rect title")
    assert bars.count() > 20
    page.close()


def test_the_split_by_time_keeps_training_before_testing():
    windows = made_windows(every_s=20.0)
    train, test = choice.time_split(windows, 0.6)
    assert train and test
    last_trained = max(w.track.t[-1] for w in train)
    assert all(w.before.t[0] >= last_trained for w in test)  # nothing a test window reads was trained on
    spans = [(w.before.t[0], w.track.t[-1]) for w in windows]
    cut = min(a for a, _ in spans) + 0.6 * (max(b for _, b in spans) - min(a for a, _ in spans))
    across = [w for w, (a, b) in zip(windows, spans, strict=True) if a < cut < b]
    assert len(train) + len(test) + len(across) == len(windows)


def test_inner_splits_keep_a_player_of_each_class_to_learn_from():
    windows = made_windows(every_s=20.0)
    how, splits = choice.inner_splits(windows)
    assert how == "3 folds by player" and len(splits) == 3
    for tr, te in splits:
        assert {w.agent for w in tr}.isdisjoint({w.agent for w in te})
        assert {w.label for w in tr} == {OWN, OPP}
    # one player of a class: split by time instead
    one = next(w.agent for w in windows if w.label == OWN)
    lone = [w for w in windows if w.label == OPP and w.agent != one] + [w for w in windows if w.agent == one]
    how, splits = choice.inner_splits(lone)
    assert how.startswith("a split by time") and len(splits) == 1


def test_a_split_by_time_keeps_the_thesis_model():
    """Held out by time, the windows are of the players trained on, which cannot show how a model carries over to
    new ones: the thesis's chain is kept, its undecided rule read off those held-out windows."""
    windows = made_windows(every_s=20.0)
    one = next(w.agent for w in windows if w.label == OWN)
    lone = [w for w in windows if w.label == OPP and w.agent != one] + [w for w in windows if w.agent == one]
    name, chosen = choice.choose(choice.TASKS["recognise"], lone, 4500.0, 9000.0, 6000.0)
    assert chosen["split"] == choice.BY_TIME
    assert choice.candidates([OWN, OPP])[0] == "window_regression" != name == "markov_chain" == chosen["chosen"]
    assert "thesis's model kept" in chosen["why"] and 0.5 <= chosen["min_belief"] <= 1
    assert set(chosen["log_loss"]) == set(choice.candidates([OWN, OPP]))
