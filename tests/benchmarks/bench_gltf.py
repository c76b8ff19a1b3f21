"""glTF export and import times against the issue's targets (issue 12 §5).

Targets: export of the showcase (fit, write to bytes and measure) at most 1 s; import of a glTF
of 100 nodes and 100,000 keys (each node a CUBICSPLINE translation and a LINEAR rotation of 500
keys each) at most 2 s, parse to scene with every channel's deviation measured. Ratios are the
measured time over the target (below 1 meets it). Run as ``python -m tests.benchmarks.bench_gltf``
or ``python tests/benchmarks/bench_gltf.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

if __package__ in (None, ""):  # run as a script: the repository on the path
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from core.gltf.container import BufferBuilder, pack_glb
from core.gltf.export import export_scene
from core.gltf.import_ import scene_from_asset
from core.gltf.reader import parse_bytes
from core.scene_io import load_scene
from tests.benchmarks._timing import best_time

SHOWCASE = Path(__file__).resolve().parents[2] / "resources" / "examples" / "showcase.json"
EXPORT_TARGET = 1.0
IMPORT_TARGET = 2.0
NODES = 100
KEYS = 100_000


def big_gltf(nodes: int, keys: int, seed: int = 0) -> bytes:
    """A .glb of ``nodes`` nodes, each with a CUBICSPLINE translation and a LINEAR rotation of
    keys / (2 · nodes) keys, one key per frame at 24 fps."""
    rng = np.random.default_rng(seed)
    per = max(2, keys // (2 * nodes))
    doc: dict = {"asset": {"version": "2.0"}, "nodes": [], "scenes": [{"nodes": []}]}
    buffers = BufferBuilder(doc)
    times = buffers.floats(np.arange(per) / 24.0, bounds=True)
    animation: dict = {"channels": [], "samplers": []}
    for i in range(nodes):
        doc["nodes"].append({"name": f"n{i}"})
        doc["scenes"][0]["nodes"].append(i)
        walk = np.cumsum(rng.normal(size=(per, 3)), axis=0)
        triples = np.stack([rng.normal(size=(per, 3)), walk, rng.normal(size=(per, 3))], axis=1)
        angles = np.cumsum(rng.normal(0.0, 0.05, per))
        quats = np.stack([np.zeros(per), np.sin(angles / 2), np.zeros(per), np.cos(angles / 2)], 1)
        for path, kind, output in (
            ("translation", "CUBICSPLINE", triples.reshape(-1, 3)),
            ("rotation", "LINEAR", quats),
        ):
            animation["samplers"].append(
                {"input": times, "interpolation": kind, "output": buffers.floats(output)}
            )
            animation["channels"].append(
                {"sampler": len(animation["samplers"]) - 1, "target": {"node": i, "path": path}}
            )
    doc["animations"] = [animation]
    data = buffers.data()
    return pack_glb(doc, data)


def main(scale: float = 1.0) -> dict[str, dict[str, float]]:
    """Measure and print; ``scale`` shrinks the import file (the showcase is always whole)."""
    repeats = 3 if scale >= 1.0 else 1
    scene = load_scene(SHOWCASE)
    exported: list = []
    export_time = best_time(lambda: exported.append(export_scene(scene).to_bytes(True)), repeats)
    nodes = max(2, round(NODES * scale))
    keys = max(8, round(KEYS * scale))
    blob = big_gltf(nodes, keys)
    import_time = best_time(lambda: scene_from_asset(parse_bytes(blob)), repeats)
    figures = {
        "export_showcase": {
            "seconds": export_time,
            "bytes": float(len(exported[-1])),
            "ratio_to_target": export_time / EXPORT_TARGET,
        },
        "import": {
            "nodes": float(nodes),
            "keys": float(keys),
            "seconds": import_time,
            "ratio_to_target": import_time / IMPORT_TARGET,
        },
    }
    print(
        f"export of the showcase: {export_time:.3f} s ({len(exported[-1])} bytes; "
        f"target ≤ {EXPORT_TARGET:g} s, ratio {export_time / EXPORT_TARGET:.2f})"
    )
    print(
        f"import of {nodes} nodes, {keys} keys: {import_time:.3f} s "
        f"(target ≤ {IMPORT_TARGET:g} s, ratio {import_time / IMPORT_TARGET:.2f})"
    )
    return figures


if __name__ == "__main__":
    main()
