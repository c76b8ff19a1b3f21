"""Inbetweener's model and its math: pure numpy, never Qt.

Curves, arc length, eases, quaternions and frames live in the submodules; import them directly
(``from core.splines import natural_cubic``) so that importing ``core`` stays cheap.
"""

__version__ = "0.1.0"
