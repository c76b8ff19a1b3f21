"""An expression channel over 1e6 frames against the same formula written in numpy by hand.

Run as ``python -m tests.benchmarks.expressions``. Two figures, target ≤ 10× each: the parsed
expression alone (``Expression.evaluate``, another channel's values given), and the channel in
a scene (``Scene.channels``: the keyed track it reads is evaluated too) against the track's
evaluation plus the hand-written numpy.
"""

from __future__ import annotations

import numpy as np

from core.expressions import parse
from core.scene import Scene, SceneObject
from core.track import Track
from tests.benchmarks._timing import best_time

FRAMES = 1_000_000
REPEATS = 5
TEXT = "0.5*sin(frame/8) + ball.y * clamp(time, 0, 2) + noise(frame / 24)"


def main(scale: float = 1.0) -> dict:
    """Time both ways on int(1e6 · scale) frames (at least 2), print and return the figures."""
    from core.expressions import noise

    n = max(2, int(FRAMES * scale))
    frames = np.arange(n, dtype=np.float64)
    track = Track.from_keys([0, n / 3, n], [0.0, 4.0, 1.0])
    ball_y = track.evaluate(frames)
    expression = parse(TEXT)

    def by_hand(y: np.ndarray) -> np.ndarray:
        return 0.5 * np.sin(frames / 8) + y * np.clip(frames / 24, 0, 2) + noise(frames / 24)

    parsed_s = best_time(lambda: expression.evaluate(frames, 24.0, {"ball.y": ball_y}), REPEATS)
    hand_s = best_time(lambda: by_hand(ball_y), REPEATS)
    scene = Scene(
        objects=[
            SceneObject("ball", tracks={"y": track}),
            SceneObject("o", expressions={"y": TEXT}),
        ]
    )
    scene_s = best_time(lambda: scene.channels(frames), REPEATS)
    hand_track_s = best_time(lambda: by_hand(track.evaluate(frames)), REPEATS)
    error = float(np.max(np.abs(scene.channels(frames)["o"]["y"] - by_hand(ball_y))))
    result = {
        "frames": n,
        "expression_s": parsed_s,
        "numpy_s": hand_s,
        "time_ratio_expression_to_numpy": parsed_s / hand_s,
        "scene_channel_s": scene_s,
        "track_and_numpy_s": hand_track_s,
        "time_ratio_scene_to_numpy": scene_s / hand_track_s,
        "max_difference": error,
    }
    print(f"expression channel {TEXT!r}, {n} frames (best of {REPEATS})")
    print(f"  parsed expression {parsed_s * 1e3:9.2f} ms   numpy by hand {hand_s * 1e3:9.2f} ms")
    print(f"  ratio: {result['time_ratio_expression_to_numpy']:.2f} (target ≤ 10)")
    print(
        f"  in a scene        {scene_s * 1e3:9.2f} ms   track + numpy {hand_track_s * 1e3:9.2f} ms"
    )
    print(f"  ratio: {result['time_ratio_scene_to_numpy']:.2f} (target ≤ 10)")
    print(f"  largest difference: {error:.3g}")
    return result


if __name__ == "__main__":
    main()
