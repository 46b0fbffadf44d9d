"""gesture.predict (one text and the batch form), WordPrediction, model_name."""

import concurrent.futures
import json

import pytest

import gesture
from conftest import SHORT_TEXT, run_cli


def test_one_prediction_per_word_as_the_cli_predicts(cli):
    predictions = gesture.predict(SHORT_TEXT, "surprise", model="baseline")
    expected = json.loads(run_cli(cli, "predict", "--json", "--model", "baseline", "--text", SHORT_TEXT,
                                  "--emotion", "surprise"))
    assert len(predictions) == len(expected["words"]) == 8
    for p, e in zip(predictions, expected["words"]):
        assert isinstance(p, gesture.WordPrediction)
        assert (p.word, p.index, p.placement) == (e["word"], e["index"], e["placement"])
        assert p.probability == e["placement_probability"]
        assert p.intensity == e["intensity"]
    assert [p.index for p in predictions] == list(range(8))


def test_fields_and_dict():
    p = gesture.predict("huge", "joy", model="baseline")[0]
    d = p.to_dict()
    assert d == {"word": "huge", "index": 0, "placement": p.placement, "probability": p.probability,
                 "intensity": p.intensity}
    assert 0.0 <= p.probability <= 1.0 and 0.0 <= p.intensity <= 1.0
    assert repr(p).startswith("WordPrediction(word='huge', index=0, placement=")


def test_the_default_model_is_the_one_models_default_json_names():
    assert gesture.model_name() == gesture.model_name("baseline") == "lexical-baseline"
    assert gesture.predict(SHORT_TEXT, "joy") == gesture.predict(SHORT_TEXT, "joy", model="baseline")


def test_batch_form_gives_one_list_per_text():
    texts = [SHORT_TEXT, "Hello there.", "A huge mountain!"]
    batch = gesture.predict(texts, "anger", model="baseline")
    assert len(batch) == 3
    for text, predictions in zip(texts, batch):
        assert predictions == gesture.predict(text, "anger", model="baseline")
    assert gesture.predict((), "joy") == []


def test_gesture_marks_are_applied():
    marked = 'The <mark name="gesture:none"/>huge wave <mark name="gesture:force"/>crashed.'
    predictions = gesture.predict(marked, "surprise", model="baseline")
    assert [p.word for p in predictions] == ["The", "huge", "wave", "crashed"]
    assert predictions[1].placement is False
    assert predictions[3].placement is True


def test_errors_carry_the_clis_ids():
    with pytest.raises(gesture.Error) as caught:
        gesture.predict("...", "joy")
    assert caught.value.id == "predict.text"
    assert caught.value.field == "text"
    with pytest.raises(gesture.Error) as caught:
        gesture.predict(["fine", "!!"], "joy")
    assert (caught.value.id, caught.value.field) == ("predict.text", "texts[1]")
    with pytest.raises(gesture.Error) as caught:
        gesture.predict('a <mark name="gesture:bogus"/>word', "joy")
    assert caught.value.id.startswith("markup.")
    with pytest.raises(gesture.Error) as caught:
        gesture.predict("word", "joy", model="/nonexistent/model")
    assert caught.value.id.startswith("model.")
    with pytest.raises(TypeError):
        gesture.predict(42, "joy")


def test_threads_share_the_cached_predictor():
    texts = [f"The huge wave number {i} crashed on the tiny boat." for i in range(16)]
    sequential = [gesture.predict(t, "fear", model="baseline") for t in texts]
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(lambda t: gesture.predict(t, "fear", model="baseline"), texts))
    assert threaded == sequential
