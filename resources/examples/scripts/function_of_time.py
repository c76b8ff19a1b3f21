"""Avars as functions of time and of each other: a bouncing ball and its shadow.

inbetweener run resources/examples/scripts/function_of_time.py -o ball.json
"""

import numpy as np

from core.scene import SceneObject
from core.track import Track

scene.frame_range = (1.0, 72.0)
ball = scene.add_object(SceneObject("ball"))
shadow = scene.add_object(SceneObject("shadow"))

# Height: a function of time (seconds), kept as an expression channel, exact at every frame.
ball.set_expression("y", "4 * abs(sin(time * pi))")
# Across: the same idea sampled to keys every 6 frames (then editable like any keyed track).
ball.set_track("x", Track.from_function(lambda f: f / 12, 1, 72, step=6))

# The shadow follows the ball across and shrinks as the ball rises: connections.
scene.connect("ball.x", "shadow.x")
scene.connect("ball.y", "shadow.scale", -0.15, 1.0)
# A channel of one's own, driven by noise (for a wobble a script or file may read).
shadow.set_expression("wobble", "0.2 * noise(frame / 10)")

# An expression channel turned into keys (a track sampled every 2 frames).
scene.to_keys("shadow.wobble", step=2)

values = scene.channels([1.0, 13.0, 25.0])
print("ball.y at 1, 13, 25:", np.round(values["ball"]["y"], 4).tolist())
print("shadow scale at 13:", round(float(scene.bake(13.0)["shadow"]["scale"]), 4))
