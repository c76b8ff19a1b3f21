"""Running a script, the program's animation language, on a scene: the one runner of
``inbetweener run`` and the editor's Script dock (``Document.run_script``). Qt-free.

A script runs as ``python SCRIPT`` would, with the global ``scene``; what it leaves there is
checked as a file load checks a scene (``checked_script_result``), so an invalid result is
refused with every problem's JSON path. An error in the script is a ``ScriptError`` carrying its
own traceback (its file and lines, none of the runner's frames).
"""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from core.scene import Scene

__all__ = [
    "ScriptError",
    "ScriptStopped",
    "checked_script_result",
    "problem_line",
    "run_script",
    "run_script_in_editor",
]


def problem_line(file: str, json_path: str, reason: str) -> str:
    """One problem as the command line prints it: ``FILE: json.path: reason``."""
    return f"{file}: {json_path}: {reason}" if json_path else f"{file}: {reason}"


class ScriptError(Exception):
    """The script raised: ``lines`` is its traceback, from its own first frame on."""

    def __init__(self, lines: list[str]) -> None:
        self.lines = lines
        super().__init__("".join(lines))


class ScriptStopped(Exception):
    """Raised inside a running script to stop it (the Script dock's Stop)."""


def _script_traceback(error: BaseException, script: str) -> list[str]:
    """The traceback of error without the frames of this module and runpy before the script's."""
    import traceback

    summary = traceback.TracebackException.from_exception(error)
    target = os.path.realpath(script)
    stack = list(summary.stack)
    start = next(
        (i for i, frame in enumerate(stack) if os.path.realpath(frame.filename) == target),
        len(stack),
    )
    summary.stack = traceback.StackSummary.from_list(stack[start:])
    return list(summary.format())


def run_script(script: str, scene: Scene) -> Any:
    """Run the Python file script as ``python SCRIPT`` would (``__name__`` "__main__", its folder
    first on sys.path, sys.argv = [SCRIPT]) with the global ``scene``; returns what it left in
    ``scene``. ``sys.exit()`` or ``sys.exit(0)`` ends it normally; another exit code passes on
    as SystemExit; any other exception raises ScriptError with the script's traceback."""
    import builtins

    with open(script, "rb") as file:
        source = file.read()
    namespace: dict[str, Any] = {
        "__name__": "__main__",
        "__file__": script,
        "__builtins__": builtins,
        "scene": scene,
    }
    saved_path, saved_argv = list(sys.path), list(sys.argv)
    sys.path.insert(0, os.path.dirname(os.path.abspath(script)))
    sys.argv = [script]
    try:
        code = compile(source, script, "exec", dont_inherit=True)
        exec(code, namespace)  # the user's explicit act: ``inbetweener run`` or the Run button
    except SystemExit as error:
        if error.code not in (None, 0):
            raise
    except (KeyboardInterrupt, ScriptStopped):
        raise
    except BaseException as error:
        raise ScriptError(_script_traceback(error, script)) from error
    finally:
        sys.path[:], sys.argv[:] = saved_path, saved_argv
    return namespace.get("scene")


def run_script_in_editor(script: str, scene: Scene) -> Any:
    """``run_script`` as the editor runs it: it has no exit code to pass on, so a non-zero
    ``sys.exit`` is a ScriptError saying the code (the Script dock and ``Document.run_script``)."""
    try:
        return run_script(script, scene)
    except SystemExit as error:
        raise ScriptError([f"the script exited with {error.code!r}\n"]) from error


def checked_script_result(result: Any, script: str) -> list[str]:
    """What is wrong with the scene a script left, as ``SCRIPT: json.path: reason`` lines."""
    from core.scene import Scene
    from core.scene_io import SceneFileError, scene_from_dict, scene_to_dict

    if not isinstance(result, Scene):
        return [problem_line(script, "", f"'scene' is a {type(result).__name__}, not a Scene")]
    try:
        scene_from_dict(scene_to_dict(result))  # every check of a file load, with JSON paths
        result.validate()
    except SceneFileError as error:
        return [problem_line(script, p, r) for p, r in error.problems]
    except ValueError as error:
        return [problem_line(script, "", line) for line in str(error).splitlines()]
    return []
