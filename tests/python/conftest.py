"""Shared fixtures of the gesture module's pytest suite (tests/python; ctest -L python runs it).

ctest sets PYTHONPATH to build/python and GESTURE_CLI to the gesture executable; run by hand:
    PYTHONPATH=build/python GESTURE_CLI=build/src/cli/gesture python3 -m pytest tests/python
"""

import os
import subprocess

import pytest

import gesture

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEMO_TEXT = "When I was young, we climbed a huge mountain, and the view from the top was absolutely wonderful."
SHORT_TEXT = "The huge wave crashed on the tiny boat."


def has_render():
    return hasattr(gesture, "render")


needs_render = pytest.mark.skipif(not has_render(), reason="the module was built without MuJoCo/OSMesa")


@pytest.fixture(scope="session")
def cli():
    """The gesture executable: $GESTURE_CLI, else build/src/cli/gesture."""
    path = os.environ.get("GESTURE_CLI") or os.path.join(ROOT, "build", "src", "cli", "gesture")
    if not os.access(path, os.X_OK):
        pytest.fail(f"no gesture executable at {path} (set GESTURE_CLI)")
    return path


def run_cli(cli_path, *args):
    """Runs the CLI, failing the test with its stderr when it fails."""
    done = subprocess.run([cli_path, *args], capture_output=True, text=True)
    assert done.returncode == 0, f"gesture {' '.join(args)}: exit {done.returncode}\n{done.stderr}"
    return done.stdout


@pytest.fixture(scope="session")
def demo_render(tmp_path_factory):
    """The demo sentence in joy, lexical baseline, no video, written to a folder of the session."""
    if not has_render():
        pytest.skip("the module was built without MuJoCo/OSMesa")
    folder = tmp_path_factory.mktemp("demo") / "py"
    return gesture.render(DEMO_TEXT, "joy", output=folder, model="baseline", video=False)
