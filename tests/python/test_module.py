"""The module itself: version, emotions, data root, gesture.Error."""

import pickle
import re

import pytest

import gesture
from conftest import run_cli


def test_version_is_the_clis(cli):
    assert run_cli(cli, "--version").strip() == f"gesture {gesture.__version__}"
    assert re.fullmatch(r"\d+\.\d+\.\d+", gesture.__version__)


def test_emotions_in_canonical_order():
    assert gesture.EMOTIONS == ("neutral", "joy", "sadness", "anger", "fear", "surprise", "disgust", "contempt")


def test_data_root_holds_the_shipped_data():
    import os

    root = gesture.data_root()
    assert os.path.isfile(os.path.join(root, "animations", "library.json"))
    assert os.path.isfile(os.path.join(root, "robots", "haru", "scene.xml"))


def test_errors_carry_the_clis_id_and_message():
    with pytest.raises(gesture.Error) as caught:
        gesture.predict("hello", "bored")
    e = caught.value
    assert e.id == "emotion.unknown"
    assert str(e).startswith("[gesture.emotion.unknown] ")
    assert e.message in str(e)
    assert "neutral, joy, sadness" in e.message
    assert (e.file, e.line, e.column, e.field) == ("", 0, 0, "")
    assert isinstance(e, Exception)


def test_errors_name_file_line_and_field(tmp_path):
    bad = tmp_path / "timing.json"
    bad.write_text('{"gestures": [], "summary": \n  nope}')
    with pytest.raises(gesture.Error) as caught:
        gesture.load_timing(bad)
    e = caught.value
    assert e.id == "report.input"
    assert e.file == str(bad)
    assert e.line == 2
    assert str(e).startswith(f"[gesture.report.input] {bad}:2")


def test_errors_pickle_with_their_fields():
    e = gesture.Error("[gesture.x.y] f.json:3: a: bad", id="x.y", message="bad", file="f.json", line=3, field="a")
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is gesture.Error
    assert (back.id, back.message, back.file, back.line, back.field) == ("x.y", "bad", "f.json", 3, "a")
    assert str(back) == str(e)
