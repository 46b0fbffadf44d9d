"""gesture.Library, Clip, lint_library and LintReport: loading, listing and linting a mapping."""

import json
import os
import shutil

import numpy as np
import pytest

import gesture
from conftest import ROOT


@pytest.fixture(scope="module")
def library():
    return gesture.Library()


def test_the_shipped_library(library):
    assert library.name == "haru-basic"
    assert library.source.endswith(os.path.join("animations", "library.json"))
    assert library.bins == [("low", 0.0, 0.4), ("mid", 0.4, 0.7), ("high", 0.7, 1.0)]
    assert library.idle.loop and library.idle is not None
    assert library.clips[0].name == library.idle.name
    assert len(library.clips) == 1 + 8 * 3 * 2


def test_listing_by_emotion_and_bin(library):
    assert [c.name for c in library.clips_for("joy", "high")] == ["joy_high", "joy_high_b"]
    assert library.bin_for(0.82) == "high" and library.bin_for(-3) == "low"
    rows = library.entries()
    assert len(rows) == 8 * 3 * 2
    assert rows[0].keys() == {"emotion", "bin", "clip", "duration_s", "stroke_s", "stroke_joint"}
    assert [r["emotion"] for r in rows[::6]] == list(gesture.EMOTIONS)
    # the variant rule: never the previous gesture's clip when the bin has another
    first = library.choose("joy", 0.9, word_index=0)
    assert library.choose("joy", 0.9, word_index=2, previous_clip=first.name).name != first.name


def test_a_clip_and_its_curve(library):
    clip = library.clip("joy_high")
    assert (clip.emotion, clip.intensity_bin) == ("joy", "high")
    assert clip.duration_s == pytest.approx(1.2)
    assert clip.sync.keys() == {"start", "ready", "stroke", "relax", "end"}
    assert 0 <= clip.sync["stroke"] <= clip.duration_s
    assert clip.stroke_joint in clip.joints
    curve = clip.sample(np.linspace(0.0, clip.duration_s, 25))
    assert curve.shape == (25, len(clip.joints)) and curve.dtype == np.float64
    column = curve[:, clip.joints.index(clip.stroke_joint)]
    assert np.abs(column).max() > 0.01, "the stroke joint moves"
    with pytest.raises(gesture.Error) as caught:
        library.clip("nope")
    assert caught.value.id == "library.value"


def test_lint_of_the_shipped_library(library):
    report = library.lint()
    assert report.ok and bool(report) and report.issues == []
    assert report.clip_count == len(library.clips)
    assert report.entry_count == 8 * 3
    assert gesture.lint_library().ok


def test_a_broken_library_lists_every_issue_and_does_not_load(tmp_path):
    mine = tmp_path / "animations"
    shutil.copytree(os.path.join(ROOT, "animations"), mine)
    clip = json.loads((mine / "joy_high.json").read_text())
    clip["duration_s"] = -1
    (mine / "joy_high.json").write_text(json.dumps(clip))
    index = json.loads((mine / "library.json").read_text())
    index["clips"]["sadness"]["low"] = ["missing.json"]
    (mine / "library.json").write_text(json.dumps(index))

    report = gesture.lint_library(mine / "library.json")
    assert not report.ok
    assert len(report.issues) >= 2
    assert all(isinstance(e, gesture.Error) for e in report.issues)
    assert {e.id.split(".")[0] for e in report.issues} <= {"clip", "library", "io"}
    assert any("joy_high.json" in e.file for e in report.issues)
    with pytest.raises(gesture.Error) as caught:
        gesture.Library(mine / "library.json")
    assert caught.value.id.split(".")[0] in ("clip", "library")
