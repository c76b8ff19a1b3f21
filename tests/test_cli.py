"""The ``inbetweener`` console script: installed, prints its version and usage."""

import shutil
import subprocess
import sys

import core
from app.cli import main


def test_version_flag_prints_the_package_version(capsys):
    try:
        main(["--version"])
    except SystemExit as stop:
        assert stop.code == 0
    assert capsys.readouterr().out.strip() == f"inbetweener {core.__version__}"


def test_help_names_the_program(capsys):
    try:
        main(["--help"])
    except SystemExit as stop:
        assert stop.code == 0
    assert "usage: inbetweener" in capsys.readouterr().out


def test_unknown_option_fails_with_usage(capsys):
    try:
        main(["--no-such-option"])
    except SystemExit as stop:
        assert stop.code == 2
    assert "unrecognized arguments" in capsys.readouterr().err


def test_console_script_is_installed_and_runs():
    script = shutil.which("inbetweener") or shutil.which(
        "inbetweener", path=str(__import__("pathlib").Path(sys.executable).parent)
    )
    assert script is not None, "the inbetweener console script is not installed"
    result = subprocess.run([script, "--version"], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == f"inbetweener {core.__version__}"
