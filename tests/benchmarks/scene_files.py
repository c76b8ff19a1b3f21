"""Scene files of 100 tracks × 10,000 keys (1e6 keys): save, load + validate, size, peak memory.

Run as ``python -m tests.benchmarks.scene_files``. Targets (issue 3 §7): load + validate ≤ 2 s and
save ≤ 2 s for 1e6 keys, scaled linearly with ``scale``; the ratios are time / target. The
reference measured in the same run is the standard library's ``json.loads`` of the same text (the
floor for any loader on it). Two layouts: "auto" (auto-clamped Bézier keys: frames and values
only, handles computed on first evaluation) and "free" (every key free: its handles stored too).
``load_s`` builds the Scene and every Track; ``first_evaluation_s_per_track`` is the one-off
handle and table computation of a track's first evaluation (core.track's, measured on 10
tracks). Peak memory is tracemalloc's peak during a load (run separately, untimed) and the
process's maximum resident set size.
"""

from __future__ import annotations

import json
import os
import resource
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

from core.scene import Scene, SceneObject
from core.scene_io import load_scene, save_scene
from core.track import Track
from tests.benchmarks._timing import best_time

TRACKS = 100
KEYS = 10_000
OBJECTS = 10
REPEATS = 3
TARGET_S = 2.0


def _scene(keys: int, tangent: str, seed: int = 0) -> Scene:
    """TRACKS tracks of keys keys each on OBJECTS objects (x, y, z and extra channels)."""
    rng = np.random.default_rng(seed)
    frames = np.arange(keys, dtype=np.float64)
    per_object = TRACKS // OBJECTS
    channels = ["x", "y", "z", *(f"extra_{i}" for i in range(per_object - 3))]
    objects = []
    for o in range(OBJECTS):
        tracks = {}
        for channel in channels:
            values = rng.normal(size=keys)
            track = Track.from_keys(frames, values, tangent=tangent)
            if tangent == "free":
                offsets = rng.uniform(0.1, 0.3, size=(keys, 2)) * np.array([1.0, 1.0])
                base = np.column_stack([frames, values])
                track = Track.from_keys(
                    frames, values, tangent="free", left=base - offsets, right=base + offsets
                )
            tracks[channel] = track
        objects.append(SceneObject(f"object_{o}", tracks=tracks))
    return Scene(24.0, (0.0, float(keys - 1)), objects)


def _peak_load_bytes(path: Path) -> int:
    tracemalloc.start()
    try:
        load_scene(path)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def _max_rss_bytes() -> int:
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return int(rss if sys.platform == "darwin" else rss * 1024)


def _layout(keys: int, tangent: str, folder: Path, target_s: float) -> dict:
    scene = _scene(keys, tangent)
    path = folder / f"{tangent}.json"
    save_s = best_time(lambda: save_scene(scene, path), REPEATS)
    text = path.read_text("utf-8")
    parse_s = best_time(lambda: json.loads(text), REPEATS)
    load_s = best_time(lambda: load_scene(path), REPEATS)
    first = next(iter(load_scene(path).objects.values()))
    start = time.perf_counter()
    for track in first.tracks.values():
        track.evaluate(0.5)
    first_evaluation_s = (time.perf_counter() - start) / len(first.tracks)
    size = os.path.getsize(path)
    peak = _peak_load_bytes(path)
    return {
        "keys": keys * TRACKS,
        "file_bytes": size,
        "bytes_per_key": size / (keys * TRACKS),
        "save_s": save_s,
        "load_s": load_s,
        "json_parse_s": parse_s,
        "first_evaluation_s_per_track": first_evaluation_s,
        "load_peak_traced_bytes": peak,
        "save_ratio_to_target": save_s / target_s,
        "load_ratio_to_target": load_s / target_s,
        "load_ratio_to_json_parse": load_s / parse_s,
    }


def main(scale: float = 1.0) -> dict:
    """Save and load 100 tracks of int(10,000 · scale) keys (at least 2) in both layouts."""
    keys = max(2, int(KEYS * scale))
    target_s = TARGET_S * keys / KEYS
    result: dict = {"tracks": TRACKS, "keys_per_track": keys, "target_s": target_s}
    with tempfile.TemporaryDirectory() as folder:
        for tangent in ("auto-clamped", "free"):
            name = "auto" if tangent == "auto-clamped" else "free"
            result[name] = _layout(keys, tangent, Path(folder), target_s)
    result["max_rss_bytes"] = _max_rss_bytes()
    print(
        f"scene files, {TRACKS} tracks × {keys} keys = {TRACKS * keys} keys "
        f"(best of {REPEATS}; target ≤ {target_s:.3g} s each way)"
    )
    for name in ("auto", "free"):
        r = result[name]
        print(
            f"  {name:4}  file {r['file_bytes'] / 1e6:7.2f} MB ({r['bytes_per_key']:.1f} B/key)  "
            f"save {r['save_s']:.3f} s (ratio {r['save_ratio_to_target']:.2f})  "
            f"load+validate {r['load_s']:.3f} s (ratio {r['load_ratio_to_target']:.2f}; "
            f"{r['load_ratio_to_json_parse']:.2f}× json.loads {r['json_parse_s']:.3f} s)"
        )
        print(
            f"        first evaluation of a track {r['first_evaluation_s_per_track']:.3f} s "
            "(handles and tables, once; not part of load); "
            f"load peak {r['load_peak_traced_bytes'] / 1e6:.0f} MB traced"
        )
    print(f"  process max RSS {result['max_rss_bytes'] / 1e6:.0f} MB")
    return result


if __name__ == "__main__":
    main()
