"""gesture.check, CheckResult, Finding and gesture.load_timing, against `gesture check`."""

import json
import subprocess

import pytest

import gesture
from conftest import needs_render


@needs_render
def test_load_timing_is_the_files_dict(demo_render):
    on_disk = json.loads(open(demo_render.files["timing.json"]).read())
    assert gesture.load_timing(demo_render.folder) == on_disk
    assert gesture.load_timing(demo_render.files["timing.json"]) == on_disk
    assert demo_render.timing == on_disk


@needs_render
def test_a_passing_check_is_the_clis_report(cli, demo_render):
    result = gesture.check(demo_render)
    assert isinstance(result, gesture.CheckResult)
    assert result.passed and bool(result) and result.findings == []
    assert result.timing == demo_render.timing
    assert result.timing_path.endswith("timing.json")
    done = subprocess.run([cli, "check", demo_render.folder, "--band", "tight"], capture_output=True, text=True)
    assert done.returncode == 0
    assert result.text == done.stdout == str(result)
    assert gesture.check(demo_render.folder, band="lenient").passed


@needs_render
def test_a_golden_finding_names_the_word_and_clip(cli, demo_render, tmp_path):
    golden = json.loads(open(demo_render.files["timing.json"]).read())
    g = golden["gestures"][0]
    g["sim_stroke_ms"] = round(g["sim_stroke_ms"] + 40.0, 1)
    g["delta_ms"] = round(g["delta_ms"] + 40.0, 1)
    path = tmp_path / "golden.json"
    path.write_text(json.dumps(golden, indent=2))

    result = gesture.check(demo_render, golden=path)
    assert not result.passed
    assert [f.kind for f in result.findings] == ["moved"]
    f = result.findings[0]
    assert (f.word, f.word_index, f.clip, f.gesture) == (g["word"], g["word_index"], g["clip"], -1)
    assert "sim_stroke_ms moved -40.0 ms" in f.message
    done = subprocess.run([cli, "check", demo_render.folder, "--band", "tight", "--golden", str(path)],
                          capture_output=True, text=True)
    assert done.returncode == 1
    assert result.text == done.stdout
    assert f"FAIL {f.message}\n" in done.stdout
    assert gesture.check(demo_render, golden=path, tolerance_ms=40.0).passed
    assert gesture.check(demo_render, golden=demo_render).passed


@needs_render
def test_a_gesture_outside_the_band(demo_render, tmp_path):
    doc = json.loads(open(demo_render.files["timing.json"]).read())
    g = doc["gestures"][0]
    g["sim_stroke_ms"] = round(g["word_onset_ms"] + 100.0, 1)
    g["delta_ms"] = 100.0
    g["band"] = "lenient"
    path = tmp_path / "late.json"
    path.write_text(json.dumps(doc))
    result = gesture.check(path)
    assert result.outside_band == [0]
    assert [(f.kind, f.gesture, f.word) for f in result.findings] == [("outside_band", 0, g["word"])]
    assert "outside the tight band" in result.findings[0].message
    assert gesture.check(path, band="lenient").passed


def test_errors(tmp_path):
    with pytest.raises(gesture.Error) as caught:
        gesture.check(tmp_path / "nothing")
    assert caught.value.id == "report.read"
    with pytest.raises(gesture.Error) as caught:
        gesture.load_timing(tmp_path / "nothing.json")
    assert caught.value.id == "report.read"
    with pytest.raises(gesture.Error) as caught:
        gesture.check(tmp_path, band="strict")
    assert (caught.value.id, caught.value.field) == ("python.params", "band")
    (tmp_path / "timing.json").write_text('{"gestures": []}')
    with pytest.raises(gesture.Error) as caught:
        gesture.check(tmp_path)
    assert caught.value.id == "report.input"
    with pytest.raises(gesture.Error) as caught:
        gesture.check(42)
    assert (caught.value.id, caught.value.field) == ("python.params", "target")
