"""Qt works where the tests and the editor run: offscreen (tests) and xcb under Xvfb (the app)."""

import os
import shutil
import subprocess
import sys

import pytest


def test_pyqtgraph_plot_renders_offscreen(qtbot):
    import numpy as np
    import pyqtgraph as pg

    widget = pg.PlotWidget()
    qtbot.addWidget(widget)
    widget.resize(320, 200)
    widget.plot(np.linspace(0, 1, 50), np.linspace(0, 1, 50) ** 2, pen=pg.mkPen("r", width=1))
    widget.show()
    qtbot.waitExposed(widget)
    image = widget.grab().toImage()
    assert (image.width(), image.height()) == (320, 200)
    colours = {image.pixelColor(x, y).rgb() for x in range(0, 320, 7) for y in range(0, 200, 7)}
    assert len(colours) > 2, "the plot drew nothing but its background"


def test_xcb_platform_starts_under_xvfb():
    xvfb_run = shutil.which("xvfb-run")
    if xvfb_run is None:
        if os.environ.get("CI"):
            pytest.fail("xvfb-run is missing on CI: .ci/run should have installed xvfb")
        pytest.skip("xvfb-run is not installed here (see README: system packages)")
    probe = (
        "from PySide6.QtWidgets import QApplication, QLabel\n"
        "app = QApplication(['probe', '-platform', 'xcb'])\n"
        "label = QLabel('ok'); label.show(); app.processEvents()\n"
        "print(app.platformName())\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "QT_QPA_PLATFORM"}
    result = subprocess.run(
        [xvfb_run, "-a", sys.executable, "-c", probe],
        capture_output=True,
        text=True,
        timeout=60,
        env=env,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().endswith("xcb")
