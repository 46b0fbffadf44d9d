"""docs/python_example.py (the example of docs/python.md) runs, its DataFrame has a row per gesture of every
emotion, and its plot is a PNG. Skipped without pandas or matplotlib, which the module does not need."""

import importlib.util
import os
import sys

import pytest

from conftest import ROOT, needs_render

pytest.importorskip("pandas")
pytest.importorskip("matplotlib")


@needs_render
def test_the_sweep_and_the_plot(tmp_path):
    spec = importlib.util.spec_from_file_location("python_example", os.path.join(ROOT, "docs", "python_example.py"))
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    offsets = example.sweep()
    assert list(offsets.columns) == ["emotion", "word", "clip", "onset_ms", "offset_ms", "band"]
    import gesture

    assert set(offsets["emotion"]) == set(gesture.EMOTIONS)
    assert offsets["offset_ms"].between(-500, 500).all()
    path = tmp_path / "plot.png"
    example.plot(path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sys.modules.get("python_example") is None
