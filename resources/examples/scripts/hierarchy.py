"""Objects in a hierarchy, their orientations and a camera: a robot arm that waves.

inbetweener run resources/examples/scripts/hierarchy.py -o arm.json
"""

import math

import numpy as np

from core.orientation import FixedOrientation, LookAtOrientation
from core.quaternion import Quaternion
from core.scene import Camera, SceneObject
from core.track import Track

scene.frame_range = (1.0, 48.0)

# The base turns about y; the upper arm sits 2 up on it; the forearm 1.5 along the upper arm.
base = scene.add_object(SceneObject("base"))
base.set_orientation(FixedOrientation(Quaternion.from_axis_angle((0, 1, 0), math.radians(30))))
upper = scene.add_object(SceneObject("upper", parent="base"))
upper.set_track("y", Track.from_keys([1], [2.0]))
forearm = scene.add_object(SceneObject("forearm", parent="upper"))
forearm.set_track("x", Track.from_keys([1], [1.5]))

# The upper arm waves: its bank (degrees) is a function of time, sampled to keys every 4 frames.
upper.set_track("bank", Track.from_function(lambda f: 40 * np.sin(f / 6), 1, 48, step=4))
# The forearm follows it at half the angle: a connection (the lecture's connectAttr).
scene.connect("upper.bank", "forearm.bank", 0.5)

# A camera 10 units back, looking at the hand, zoomed in a little.
scene.camera = Camera("camera", fov=30.0, orientation=LookAtOrientation("forearm"))
scene.camera.set_track("z", Track.from_keys([1], [10.0]))

position, orientation = scene.evaluate(24.0)["forearm"]
print(f"forearm at frame 24: {np.round(position, 3).tolist()}")
