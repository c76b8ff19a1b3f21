"""`inbetweener run SCRIPT.py [SCENE] [-o OUT] [--frames A:B]`: the animation language."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from app.cli import EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_OK, main
from app.describe import describe_scene
from core.scene_io import load_scene

ROOT = Path(__file__).resolve().parents[1]
BALL = ROOT / "resources" / "examples" / "bouncing_ball.json"


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    try:
        code = main(argv)
    except SystemExit as stop:
        code = int(stop.code or 0)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _script(tmp_path: Path, text: str, name: str = "script.py") -> str:
    path = tmp_path / name
    path.write_text(text, "utf-8")
    return str(path)


BUILD = """
from core.scene import SceneObject
from core.track import Track
scene.add_object(SceneObject("ball", expressions={"y": "abs(sin(time * 3)) * 4"}))
scene.add_object(SceneObject("shadow", parent="ball"))
scene.connect("ball.y", "shadow.scale", -0.1, 1.0)
print("built", len(scene.objects))
"""


def test_a_script_builds_on_a_new_scene_and_is_saved_validated(tmp_path, capsys) -> None:
    out = tmp_path / "out.json"
    code, stdout, err = _run(["run", _script(tmp_path, BUILD), "-o", str(out)], capsys)
    assert (code, stdout, err) == (EXIT_OK, "built 2\n", "")
    scene = load_scene(out)
    assert list(scene.objects) == ["ball", "shadow"]
    assert scene.objects["shadow"].expressions["scale"].text == "ball.y * -0.1 + 1.0"


def test_without_output_the_result_is_described_like_info(tmp_path, capsys) -> None:
    script = _script(tmp_path, "scene.fps = 30\n")
    code, stdout, _ = _run(["run", script, str(BALL)], capsys)
    scene = load_scene(BALL)
    scene.fps = 30
    assert code == EXIT_OK and stdout == describe_scene(scene, script)
    assert load_scene(BALL).fps != 30  # the scene file itself is untouched


def test_frames_set_the_range_before_the_script_runs(tmp_path, capsys) -> None:
    script = _script(tmp_path, "print(scene.frame_range)\n")
    code, stdout, _ = _run(
        ["run", script, "--frames", "5:", "-o", str(tmp_path / "o.json")], capsys
    )
    assert code == EXIT_OK and stdout == "(5.0, 100.0)\n"
    code, _, err = _run(["run", script, "--frames", "200:"], capsys)
    assert code == EXIT_BAD_INPUT and "--frames: expected first ≤ last" in err


def test_a_script_error_prints_the_scripts_own_traceback_and_exits_1(tmp_path, capsys) -> None:
    _script(tmp_path, "def call(f):\n    return f()\n", "helper.py")
    script = _script(tmp_path, "import helper\n\ndef f():\n    return 1 / 0\n\nhelper.call(f)\n")
    code, stdout, err = _run(["run", script, "-o", str(tmp_path / "o.json")], capsys)
    assert code == EXIT_INTERNAL and stdout == ""
    lines = err.splitlines()
    assert lines[0] == "Traceback (most recent call last):"
    assert lines[1] == f'  File "{script}", line 6, in <module>'
    assert f'  File "{script}", line 4, in f' in lines
    assert lines[-1] == "ZeroDivisionError: division by zero"
    assert "cli.py" not in err
    assert not (tmp_path / "o.json").exists()


def test_a_syntax_error_points_at_the_script_line(tmp_path, capsys) -> None:
    script = _script(tmp_path, "x = 1\ny = (\n")
    code, _, err = _run(["run", script], capsys)
    assert code == EXIT_INTERNAL
    assert f'File "{script}", line 2' in err and "SyntaxError: '(' was never closed" in err


def test_an_invalid_result_is_refused_with_its_problems_and_exit_2(tmp_path, capsys) -> None:
    script = _script(
        tmp_path,
        "from core.scene import SceneObject\n"
        "from core.expressions import parse\n"
        "scene.add_object(SceneObject('b'))\n"
        "scene.objects['b'].expressions['x'] = parse('ghost.x + 1')\n",
    )
    out = tmp_path / "o.json"
    code, _, err = _run(["run", script, "-o", str(out)], capsys)
    assert code == EXIT_BAD_INPUT and not out.exists()
    assert err == (
        f"{script}: objects[0].tracks.x.expression: column 1: ghost.x: no object named 'ghost'\n"
    )
    code, _, err = _run(["run", _script(tmp_path, "scene = 5\n", "five.py")], capsys)
    assert code == EXIT_BAD_INPUT and "'scene' is a int, not a Scene" in err


def test_exit_codes_of_the_script_and_missing_files(tmp_path, capsys) -> None:
    out = tmp_path / "o.json"
    code, _, _ = _run(
        ["run", _script(tmp_path, "import sys\nsys.exit(0)\n"), "-o", str(out)], capsys
    )
    assert code == EXIT_OK and out.exists()
    code, _, _ = _run(["run", _script(tmp_path, "raise SystemExit(3)\n", "three.py")], capsys)
    assert code == 3
    code, _, err = _run(["run", str(tmp_path / "nope.py")], capsys)
    assert code == EXIT_BAD_INPUT and err.endswith("nope.py: no such file\n")
    code, _, err = _run(["run", _script(tmp_path, ""), str(tmp_path / "no.json")], capsys)
    assert code == EXIT_BAD_INPUT and "no.json" in err


def test_sys_path_and_argv_are_restored(tmp_path, capsys) -> None:
    before = (list(sys.path), list(sys.argv))
    _run(
        ["run", _script(tmp_path, "import sys\nprint(sys.argv[0].endswith('script.py'))\n")], capsys
    )
    assert (list(sys.path), list(sys.argv)) == before


def test_opening_validating_and_baking_never_run_code(tmp_path, capsys) -> None:
    marker = tmp_path / "ran"
    data = json.loads(BALL.read_text("utf-8"))
    data["objects"][0]["tracks"]["evil"] = {
        "expression": f"__import__('pathlib').Path({str(marker)!r}).touch()"
    }
    scene = tmp_path / "evil.json"
    scene.write_text(json.dumps(data), "utf-8")
    for argv in (["validate", str(scene)], ["info", str(scene)], ["bake", str(scene)]):
        code, _, err = _run(argv, capsys)
        assert code == EXIT_BAD_INPUT and "only the listed functions can be called" in err
    assert not marker.exists()


def test_run_imports_no_qt_in_a_fresh_interpreter(tmp_path) -> None:
    script = _script(tmp_path, BUILD)
    probe = (
        "import sys\nfrom app.cli import main\n"
        f"code = main(['run', {script!r}])\n"
        "qt = sorted(m for m in sys.modules if m.split('.')[0] in ('PySide6', 'pyqtgraph'))\n"
        "print('QT:' + ','.join(qt), file=sys.stderr)\nraise SystemExit(code)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, cwd=ROOT, check=False
    )
    assert done.returncode == 0, done.stderr
    assert done.stderr.strip().endswith("QT:")
