"""File → Export glTF… and File → Import glTF…: the editor's export writes what the command line
writes and shows its fidelity table; the import replaces the scene by the file's (a bad file is
refused with its JSON path, the document unchanged)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QMessageBox

from app.gltf_dialog import ExportDialog, ImportDialog
from core.gltf import export_scene, import_gltf
from core.scene_io import scene_to_dict

SHOWN = pytest.mark.qt_log_ignore("This plugin does not support")  # a real dialog, offscreen


@SHOWN
def test_export_writes_the_file_the_command_line_writes_and_shows_its_table(
    qtbot, main_window, tmp_path
):
    window = main_window()
    window.findChild(QAction, "export_gltf").trigger()
    dialog = window.gltf_dialog
    assert isinstance(dialog, ExportDialog)
    out = tmp_path / "scene.glb"
    dialog.path_field.setText(str(out))
    dialog.sampling.setCurrentText("linear")
    before = scene_to_dict(window.document.scene)
    dialog.export_button.click()
    assert out.read_bytes() == export_scene(window.document.scene, sampling="linear").to_bytes(True)
    report = dialog.report.toPlainText()
    assert report.startswith(f"exported: {out}")
    assert "glider" in report and "LINEAR" in report and "max deviation" in report
    assert scene_to_dict(window.document.scene) == before  # exporting changes nothing
    assert not window.document.modified
    dialog.path_field.setText(str(tmp_path / "scene.fbx"))
    assert not dialog.export()
    assert "expected a .glb or .gltf" in dialog.report.toPlainText()
    dialog.close()


@SHOWN
def test_import_replaces_the_scene_and_a_bad_file_leaves_it(qtbot, main_window, tmp_path):
    window = main_window()
    good = tmp_path / "arm.gltf"
    source = window.document.scene
    good.write_bytes(export_scene(source).to_bytes(False))
    bad = tmp_path / "bad.gltf"
    document = json.loads(good.read_text())
    document["animations"][0]["samplers"][0]["input"] = 999
    bad.write_text(json.dumps(document))

    window.findChild(QAction, "import_gltf").trigger()
    dialog = window.gltf_dialog
    assert isinstance(dialog, ImportDialog)
    before = scene_to_dict(window.document.scene)
    dialog.path_field.setText(str(bad))
    assert not dialog.import_file(ask=False)
    assert "animations[0].samplers[0].input" in dialog.report.toPlainText()
    assert scene_to_dict(window.document.scene) == before

    dialog.path_field.setText(str(good))
    dialog.fps.setValue(source.fps)
    assert dialog.import_file(ask=False)
    expected, _ = import_gltf(good, fps=source.fps)
    assert scene_to_dict(window.document.scene) == scene_to_dict(expected)
    assert window.document.file_path is None and "arm (imported)" in window.windowTitle()
    assert dialog.report.toPlainText().startswith(f"imported: {good}")
    frames = np.linspace(*source.frame_range, 7)
    moved = window.document.scene.transforms(frames)
    for name, state in source.transforms(frames).items():
        assert np.allclose(moved[name]["position"], state["position"], atol=1e-3)
    dialog.close()


def test_import_asks_before_discarding_unsaved_work(qtbot, main_window, tmp_path, monkeypatch):
    window = main_window()
    path = tmp_path / "scene.glb"
    path.write_bytes(export_scene(window.document.scene).to_bytes(True))
    window.document.insert_key("glider", "bank", 30.0)
    before = scene_to_dict(window.document.scene)
    asked = []

    def answer(*args, **kwargs):
        asked.append(args[2])
        return QMessageBox.StandardButton.Cancel

    monkeypatch.setattr(QMessageBox, "question", answer)
    dialog = ImportDialog(window, window)
    dialog.path_field.setText(str(path))
    assert not dialog.import_file()
    assert asked and "importing a glTF file" in asked[0]
    assert scene_to_dict(window.document.scene) == before and window.document.modified
    dialog.close()
