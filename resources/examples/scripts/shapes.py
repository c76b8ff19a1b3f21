"""Key-frame shape interpolation: a star that blooms into a flower and back, and a 3-D ribbon.

inbetweener run resources/examples/scripts/shapes.py -o shapes.json
"""

import numpy as np

from core.scene import SceneObject
from core.shape import Shape, ShapeKeys
from core.track import Track

scene.frame_range = (1.0, 96.0)


def polar(radii, turn=0.0):
    """A closed outline with the given radii at equal angles, starting at angle turn."""
    angles = turn + np.linspace(0.0, 2 * np.pi, len(radii), endpoint=False)
    return Shape(np.c_[radii * np.cos(angles), radii * np.sin(angles)], closed=True)


# A five-pointed star (10 points), a flower of 40 points, and the star turned by a fifth.
star = polar(np.tile([2.0, 0.8], 5))
flower = polar(1.5 + 0.4 * np.cos(5 * np.linspace(0, 2 * np.pi, 40, endpoint=False)))
turned = polar(np.tile([2.0, 0.8], 5), turn=2 * np.pi / 5)
# Shape hints: each star tip goes to a petal tip (every 8th flower point) and on to the tip of
# the turned star, so the bloom closes turned by a fifth (a pair without hints would take the
# cyclic shift of least travel).
tips = [[[2 * k, 8 * k] for k in range(5)], [[8 * k, 2 * k] for k in range(5)]]
bloom = scene.add_object(SceneObject("bloom"))
bloom.set_shape(ShapeKeys([1, 48, 96], [star, flower, turned], tips, "intrinsic"))
# The morph channel times it: hold, bloom quickly, hold, close slowly.
bloom.set_track(
    "morph", Track.from_keys([1, 12, 36, 60, 96], [0, 0, 1, 1, 2], interpolation="quad-in-out")
)

# A 3-D ribbon: an open stroke whose points ride Catmull-Rom splines through three keys.
ribbon = scene.add_object(SceneObject("ribbon", tracks={"x": Track.from_keys([1], [5.0])}))
line = np.linspace(0.0, 1.0, 12)
keys = [
    Shape(np.c_[4 * line, np.zeros(12), np.zeros(12)]),
    Shape(np.c_[4 * line, np.sin(np.pi * line), 0.5 * line]),
    Shape(np.c_[3 * line, 2 * np.sin(2 * np.pi * line), line]),
]
ribbon.set_shape(ShapeKeys([1, 40, 96], keys, None, "spline"))

outline = scene.shapes(np.array([1.0, 24.0, 48.0]))
print("bloom points:", bloom.shape.point_count, "ribbon points:", ribbon.shape.point_count)
print("bloom tip 0 at 1, 24, 48:", np.round(outline["bloom"][:, 0], 3).tolist())
