"""A path, its timing, an orientation along it, a camera following, and a bake.

inbetweener run resources/examples/scripts/path_and_timing.py -o glide.json
"""

import numpy as np

from core.orientation import LookAtOrientation, PathOrientation
from core.paths import make_path
from core.scene import Camera, SceneObject
from core.timing import EaseTiming, PairTiming, PathMotion
from core.track import Track

scene.frame_range = (1.0, 96.0)
points = [[0, 0, 0], [6, 2, -4], [12, 3, 0], [18, 1, 6], [24, 0, 0]]
path = make_path("catmull-rom", points, alpha=0.5)

# Along the path, easing in and out (sine) from frame 1 to frame 96.
glider = scene.add_object(
    SceneObject("glider", position=PathMotion(path, EaseTiming("sine", 1, 96)))
)
# Then a new timing: position-time pairs, a frame for each joint of the path.
glider.set_timing(PairTiming(path, [1, 20, 50, 70, 96], smooth=True))
# It faces along the path without twisting, and banks with the turn (an expression of its own x).
glider.set_orientation(PathOrientation("rotation-minimizing"))
glider.set_expression("bank", "-25 * sin(glider.x / 4)")

# The camera rides above the start and keeps the glider in view.
scene.camera = Camera("camera", fov=45.0, orientation=LookAtOrientation("glider"))
scene.camera.set_track("y", Track.from_keys([1], [8.0]))

# Bake: world positions, orientations and speeds at every frame.
baked = scene.bake()
speed = baked["glider"]["speed"]
print(
    f"path length {glider.position.length:.3f}, top speed {speed.max():.3f} at frame "
    f"{scene.default_frames()[np.argmax(speed)]:g}"
)
