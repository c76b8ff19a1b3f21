"""Inbetweener's desktop editor and command line (PySide6 + pyqtgraph over ``core``)."""
