"""glTF 2.0 export and import: conventions by hand and against scipy, the samplers against scipy,
every example read back by an independent reader (pygltflib + scipy) against the bake, the round
trip export → import, bad files refused with their JSON path, unsupported things reported."""

from __future__ import annotations

import copy
import json
import math
import struct
from pathlib import Path

import numpy as np
import pygltflib
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicHermiteSpline
from scipy.spatial.transform import Rotation, Slerp

from core.gltf import GltfError, export_scene, import_gltf
from core.gltf.container import pack_glb
from core.gltf.convert import (
    ASSET_TURN,
    fov_from_yfov,
    frames_from_times,
    quaternions_from_gltf,
    quaternions_to_gltf,
    times_from_frames,
    yfov_from_fov,
)
from core.gltf.import_ import scene_from_asset
from core.gltf.interpolate import evaluate_sampler
from core.gltf.reader import parse_bytes, parse_document
from core.gltf.sampling import check_frames
from core.organise import reparent
from core.orientation import KeyedOrientation
from core.quaternion import Quaternion
from core.scene import Scene, SceneObject
from core.scene_io import load_scene
from core.track import Track

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "resources" / "examples").glob("*.json"))
TOL = 1e-4
ROT = 0.01


# -- conventions ------------------------------------------------------------------------------


def test_a_quarter_turn_about_z_is_the_conjugate_in_gltf_order():
    q = Quaternion.from_axis_angle([0, 0, 1], math.pi / 2)  # turns x to y
    assert np.allclose(q.rotate([1, 0, 0]), [0, 1, 0])
    g = quaternions_to_gltf(q.as_array())
    s = math.sqrt(0.5)
    assert np.allclose(g, [0, 0, s, s])  # glTF: (x, y, z, w) of the active rotation
    assert np.allclose(quaternions_from_gltf(g), q.as_array())


@settings(max_examples=100, deadline=None)
@given(
    st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(lambda v: np.linalg.norm(v) > 0.1),
    st.floats(-3.0, 3.0),
    st.lists(st.floats(-5, 5), min_size=3, max_size=3),
)
def test_the_gltf_quaternion_turns_vectors_as_ours_does(axis, angle, v):
    q = Quaternion.from_axis_angle(axis, angle)
    g = quaternions_to_gltf(q.as_array())
    assert np.allclose(Rotation.from_quat(g).apply(v), q.rotate(v), atol=1e-12)


def test_time_is_frame_over_fps_and_fov_in_radians():
    assert times_from_frames(48.0, 24.0) == 2.0
    assert frames_from_times(2.0, 24.0) == 48.0
    assert yfov_from_fov(90.0) == pytest.approx(math.pi / 2)
    assert fov_from_yfov(math.pi / 3) == pytest.approx(60.0)


def test_the_asset_turn_points_a_models_front_along_our_forward():
    turned = Rotation.from_quat(ASSET_TURN).apply([0.0, 0.0, 1.0])  # glTF asset front
    assert np.allclose(turned, [0.0, 0.0, -1.0])  # our forward, the camera's view


def test_the_exported_dart_is_the_viewports():
    from app.views.viewport import MODEL_TRIANGLES
    from core.gltf.export import DART_TRIANGLES

    assert np.array_equal(DART_TRIANGLES, MODEL_TRIANGLES)


# -- samplers against scipy -------------------------------------------------------------------


def test_cubicspline_is_scipys_hermite_with_tangents_per_second():
    rng = np.random.default_rng(3)
    times = np.cumsum(rng.uniform(0.1, 1.0, 6))
    values, tin, tout = (rng.normal(size=(6, 3)) for _ in range(3))
    at = np.linspace(times[0], times[-1], 500)
    got = evaluate_sampler("CUBICSPLINE", False, times, values, at, tin, tout)
    for k in range(5):  # scipy's spline has one slope per knot: compare segment by segment
        inside = (at >= times[k]) & (at <= times[k + 1])
        spline = CubicHermiteSpline(
            times[k : k + 2], values[k : k + 2], np.stack([tout[k], tin[k + 1]])
        )
        assert np.allclose(got[inside], spline(at[inside]), atol=1e-12)


def test_linear_rotation_is_scipys_slerp_the_short_way():
    rng = np.random.default_rng(4)
    quats = Rotation.random(5, random_state=5).as_quat()
    quats[2] *= -1.0  # the same rotation; the short way ignores the sign
    times = np.cumsum(rng.uniform(0.2, 1.0, 5))
    at = np.linspace(times[0], times[-1], 300)
    got = evaluate_sampler("LINEAR", True, times, quats, at)
    expected = Slerp(times, Rotation.from_quat(quats))(at)
    assert np.allclose((Rotation.from_quat(got) * expected.inv()).magnitude(), 0.0, atol=1e-9)


def test_step_holds_each_key_until_the_next():
    times = np.array([0.0, 1.0, 2.0])
    values = np.array([[1.0], [2.0], [3.0]])
    got = evaluate_sampler("STEP", False, times, values, np.array([-1, 0, 0.99, 1.0, 1.5, 2, 9]))
    assert got[:, 0].tolist() == [1, 1, 1, 2, 2, 3, 3]


# -- the independent reader -------------------------------------------------------------------


def _accessor(gltf: pygltflib.GLTF2, blob: bytes, index: int) -> np.ndarray:
    accessor = gltf.accessors[index]
    view = gltf.bufferViews[accessor.bufferView]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[accessor.type]
    assert accessor.componentType == 5126 and view.byteStride in (None, 4 * width)
    start = (view.byteOffset or 0) + (accessor.byteOffset or 0)
    data = np.frombuffer(blob, "<f4", accessor.count * width, start)
    return data.reshape(accessor.count, width).astype(np.float64)


def _independent_world(path: Path, fps: float, frames: np.ndarray) -> dict[str, tuple]:
    """World (position, scipy Rotation) of every named node at frames, read with pygltflib and
    evaluated with scipy, composed as 4×4 matrices."""
    gltf = pygltflib.GLTF2().load(str(path))
    if path.suffix == ".gltf":  # the data URI, decoded by pygltflib
        gltf.convert_buffers(pygltflib.BufferFormat.BINARYBLOB)
    blob = gltf.binary_blob()
    t = frames / fps
    local: dict[int, dict[str, np.ndarray]] = {}
    for i, node in enumerate(gltf.nodes):
        n = t.size
        local[i] = {
            "translation": np.tile(node.translation or [0, 0, 0], (n, 1)).astype(float),
            "rotation": np.tile(node.rotation or [0, 0, 0, 1], (n, 1)).astype(float),
            "scale": np.tile(node.scale or [1, 1, 1], (n, 1)).astype(float),
        }
    for animation in gltf.animations:
        for channel in animation.channels:
            sampler = animation.samplers[channel.sampler]
            times = _accessor(gltf, blob, sampler.input)[:, 0]
            out = _accessor(gltf, blob, sampler.output)
            tc = np.clip(t, times[0], times[-1])
            path = channel.target.path
            if sampler.interpolation == "LINEAR" and path == "rotation":
                values = Slerp(times, Rotation.from_quat(out))(tc).as_quat()
            elif sampler.interpolation == "LINEAR":
                values = np.stack([np.interp(tc, times, out[:, j]) for j in range(3)], axis=1)
            else:
                assert sampler.interpolation == "CUBICSPLINE"
                triples = out.reshape(times.size, 3, -1)
                values = np.empty((t.size, triples.shape[2]))
                for k in range(times.size - 1):
                    inside = (tc >= times[k]) & (tc <= times[k + 1])
                    spline = CubicHermiteSpline(
                        times[k : k + 2],
                        triples[k : k + 2, 1],
                        np.stack([triples[k, 2], triples[k + 1, 0]]),
                    )
                    values[inside] = spline(tc[inside])
                if path == "rotation":
                    values /= np.linalg.norm(values, axis=1)[:, None]
            local[channel.target.node][path] = values
    parent = {c: i for i, node in enumerate(gltf.nodes) for c in node.children}
    cache: dict[int, np.ndarray] = {}

    def matrix(i: int) -> np.ndarray:
        if i not in cache:
            m = np.zeros((t.size, 4, 4))
            r = Rotation.from_quat(local[i]["rotation"]).as_matrix()
            m[:, :3, :3] = r * local[i]["scale"][:, None, :]
            m[:, :3, 3] = local[i]["translation"]
            m[:, 3, 3] = 1.0
            cache[i] = m if i not in parent else matrix(parent[i]) @ m
        return cache[i]

    out = {}
    for i, node in enumerate(gltf.nodes):
        m = matrix(i)
        scale = np.linalg.norm(m[:, :3, 0], axis=1)
        out[node.name] = (m[:, :3, 3], Rotation.from_matrix(m[:, :3, :3] / scale[:, None, None]))
    return out


def _bounds(scene: Scene, frames: np.ndarray, tol: float, rot: float) -> dict[str, tuple]:
    """How far each object's world transform may be off when each local channel is within
    (tol, rot degrees): a parent's rotation error swings the child's arm."""
    state = scene.transforms(frames)
    bounds: dict[str, tuple] = {}

    def bound(name: str) -> tuple[float, float]:
        if name not in bounds:
            obj = scene.node(name)
            if obj.parent is None:
                bounds[name] = (tol * 1.05, rot)
            else:
                pp, pr = bound(obj.parent)
                ps = state[obj.parent]["scale"]
                arm = np.max(np.linalg.norm(state[name]["local_position"], axis=1) * ps)
                bounds[name] = (pp + ps.max() * tol * 1.05 + math.radians(pr) * arm, pr + rot)
        return bounds[name]

    for obj in scene.nodes():
        bound(obj.name)
    return bounds


def _deg(a: Rotation, ours: np.ndarray) -> np.ndarray:
    theirs = Rotation.from_quat(quaternions_to_gltf(ours))
    return np.degrees((a * theirs.inv()).magnitude())


def _reparented_showcase() -> Scene:
    """The showcase with objects re-parented keeping their world pose: parent offsets that are
    not the identity (a turned, moved and scaled space between parent and child)."""
    scene = load_scene(EXAMPLES[-1])
    reparent(scene, "cart", "drone", 50.0)
    reparent(scene, "comet", "balloon", 120.0)
    assert not scene.node("cart").parent_offset.is_identity
    return scene


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_an_export_with_parent_offsets_read_back_independently_matches_the_bake(suffix, tmp_path):
    _check_export_against_bake(_reparented_showcase(), suffix, tmp_path)


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.stem)
@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_every_export_read_back_independently_matches_the_bake(example, suffix, tmp_path):
    _check_export_against_bake(load_scene(example), suffix, tmp_path)


def _check_export_against_bake(scene: Scene, suffix: str, tmp_path: Path) -> None:
    export = export_scene(scene)
    path = tmp_path / f"out{suffix}"
    path.write_bytes(export.to_bytes(suffix == ".glb"))
    frames = check_frames(*scene.frame_range, np.empty(0))
    world = _independent_world(path, scene.fps, frames)
    baked = scene.bake(frames)
    bounds = _bounds(scene, frames, TOL, ROT)
    for name, (position, rotation) in world.items():
        if name.endswith(" model"):
            continue
        far = np.linalg.norm(position - baked[name]["position"], axis=1).max()
        turn = _deg(rotation, baked[name]["orientation"]).max()
        assert far <= bounds[name][0] + 1e-6, (name, far)
        assert turn <= bounds[name][1] + 1e-6, (name, turn)
    for channel in export.channels:  # measured on the file, a cycle's jump included
        assert channel.deviation <= channel.tolerance, channel


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.stem)
def test_export_then_import_reproduces_the_bake(example):
    scene = load_scene(example)
    export = export_scene(scene)
    imported, report = scene_from_asset(parse_bytes(export.to_bytes(True)), scene.fps)
    assert report.skipped == []
    assert imported.frame_range == scene.frame_range
    assert [o.name for o in imported.nodes()] == [o.name for o in scene.nodes()]
    frames = check_frames(*scene.frame_range, np.empty(0))
    ours, theirs = scene.transforms(frames), imported.transforms(frames)
    slack = max([c.deviation for c in report.channels if c.path != "rotation"], default=0.0)
    for name in ours:
        a, b = ours[name], theirs[name]
        assert np.linalg.norm(a["local_position"] - b["local_position"], axis=1).max() <= (
            TOL * 1.05 + slack
        )
        assert (
            _deg(
                Rotation.from_quat(quaternions_to_gltf(a["local_orientation"])),
                b["local_orientation"],
            ).max()
            <= ROT + 1e-9
        )
        assert np.abs(a["local_scale"] - b["local_scale"]).max() <= TOL * 1.05 + slack
    bounds = _bounds(scene, frames, TOL * 1.05 + slack, ROT)
    for name in ours:
        far = np.linalg.norm(ours[name]["position"] - theirs[name]["position"], axis=1).max()
        assert far <= bounds[name][0] + 1e-6, (name, far)
    if scene.camera is not None:
        assert imported.camera is not None and imported.camera.fov == pytest.approx(
            scene.camera.fov
        )


# -- what auto, linear and cubic write --------------------------------------------------------


def _third_handles_scene() -> Scene:
    frames = np.array([1.0, 10.0, 30.0])
    values = np.array([0.0, 4.0, -2.0])
    gaps = np.diff(frames)
    left_values = values + np.array([1.0, -1.0, 2.0])
    right_values = values + np.array([0.5, 3.0, 0.0])
    left = np.stack([frames - np.r_[gaps[0], gaps] / 3, left_values], axis=1)
    right = np.stack([frames + np.r_[gaps, gaps[-1]] / 3, right_values], axis=1)
    x = Track.from_keys(frames, values, "bezier", "free", left=left, right=right)
    z = Track.from_keys([1.0, 20.0], [0.0, 5.0], "linear")
    obj = SceneObject("dot", tracks={"x": x, "z": z})
    return Scene(24.0, (1.0, 30.0), [obj])


def test_auto_writes_an_exact_cubicspline_for_bezier_keys_with_handles_at_thirds():
    export = export_scene(_third_handles_scene())
    (channel,) = export.channels
    assert (channel.interpolation, channel.exact) == ("CUBICSPLINE", True)
    assert channel.keys == 4  # the knots 1, 10, 20, 30
    assert channel.deviation < 1e-5  # float32 rounding only


def test_linear_sampling_writes_linear_keys_within_tolerance():
    export = export_scene(_third_handles_scene(), sampling="linear")
    (channel,) = export.channels
    assert channel.interpolation == "LINEAR" and not channel.exact
    assert channel.keys > 4 and channel.deviation <= TOL


def test_cubic_sampling_fits_hermite_keys_to_a_path_within_tolerance():
    scene = load_scene(EXAMPLES[[p.stem for p in EXAMPLES].index("flight_path")])
    cubic = export_scene(scene, sampling="cubic")
    linear = export_scene(scene, sampling="linear")
    for c in cubic.channels:
        assert c.interpolation == "CUBICSPLINE" and c.deviation <= c.tolerance * 1.05
    assert sum(c.keys for c in cubic.channels) < sum(c.keys for c in linear.channels)


# -- import -----------------------------------------------------------------------------------


def _document(samplers: list[tuple[str, str, np.ndarray, np.ndarray]], nodes=None):
    """A glTF document with node 0 "box" animated by (path, interpolation, times, output)."""
    from core.gltf.container import BufferBuilder

    doc = {"asset": {"version": "2.0"}, "nodes": nodes or [{"name": "box"}]}
    buffers = BufferBuilder(doc)
    animation = {"channels": [], "samplers": []}
    for i, (path, interpolation, times, output) in enumerate(samplers):
        animation["samplers"].append(
            {
                "input": buffers.floats(times, bounds=True),
                "output": buffers.floats(output),
                "interpolation": interpolation,
            }
        )
        animation["channels"].append({"sampler": i, "target": {"node": 0, "path": path}})
    doc["animations"] = [animation]
    data = buffers.data()
    doc["buffers"] = [{"byteLength": len(data)}]
    return doc, data


def test_a_cubicspline_translation_imports_as_bezier_keys_exactly():
    rng = np.random.default_rng(8)
    times = np.cumsum(rng.uniform(0.05, 0.5, 7)).astype(np.float32).astype(float)
    triples = rng.normal(size=(7, 3, 3))
    doc, data = _document([("translation", "CUBICSPLINE", times, triples.reshape(-1, 3))])
    scene, report = scene_from_asset(parse_document(doc, data), fps=30.0)
    obj = scene.node("box")
    t32 = times.astype(np.float32).astype(float)
    out = triples.astype(np.float32).astype(float)
    frames = np.linspace(t32[0] * 30, t32[-1] * 30, 2000)
    for j, channel in enumerate("xyz"):
        got = obj.tracks[channel].evaluate(frames)
        for k in range(6):
            inside = (frames >= t32[k] * 30 + 2e-4) & (frames <= t32[k + 1] * 30 - 2e-4)
            spline = CubicHermiteSpline(
                t32[k : k + 2], out[k : k + 2, 1, j], [out[k, 2, j], out[k + 1, 0, j]]
            )
            assert np.allclose(got[inside], spline(frames[inside] / 30), atol=1e-9)
    assert report.channels[0].interpolation == "CUBICSPLINE"


def test_linear_and_step_keys_import_as_linear_and_constant():
    times = np.array([0.0, 1.0, 2.0])
    out = np.array([[0.0, 1.0, 2.0], [3.0, 1.0, 0.0], [1.0, 1.0, 1.0]])
    doc, data = _document([("translation", "STEP", times, out)])
    scene, _ = scene_from_asset(parse_document(doc, data), fps=24.0)
    track = scene.node("box").tracks["x"]
    assert set(track.interpolations) == {"constant"}
    assert track.evaluate(np.array([0.0, 23.9, 24.0, 47.9])).tolist() == [0.0, 0.0, 3.0, 3.0]
    doc, data = _document([("translation", "LINEAR", times, out)])
    scene, _ = scene_from_asset(parse_document(doc, data), fps=24.0)
    assert scene.node("box").tracks["y"].evaluate(12.0) == pytest.approx(1.0)
    assert scene.node("box").tracks["x"].evaluate(12.0) == pytest.approx(1.5)


def test_rotations_import_as_keyed_orientations_with_the_deviation_reported():
    quats = Rotation.from_euler("y", [[0], [80], [170], [200]], degrees=True).as_quat()
    times = np.array([0.0, 0.5, 1.0, 2.0])
    doc, data = _document([("rotation", "LINEAR", times, quats)])
    scene, report = scene_from_asset(parse_document(doc, data))
    mode = scene.node("box").orientation
    assert isinstance(mode, KeyedOrientation) and mode.frames.tolist() == [0, 12, 24, 48]
    tangents = np.zeros((4, 3, 4))
    tangents[:, 1] = quats
    tangents[:, 0] = tangents[:, 2] = [0.0, 0.3, 0.0, 0.0]
    doc, data = _document([("rotation", "CUBICSPLINE", times, tangents.reshape(-1, 4))])
    scene, report = scene_from_asset(parse_document(doc, data))
    (row,) = report.channels
    assert row.interpolation == "CUBICSPLINE" and row.deviation <= 0.01
    frames = np.linspace(0, 48, 481)
    expected = evaluate_sampler(
        "CUBICSPLINE", True, times, quats, frames / 24, tangents[:, 0], tangents[:, 2]
    )
    got = scene.node("box").orientation.orientations(frames)
    assert _deg(Rotation.from_quat(expected), got).max() == pytest.approx(row.deviation, abs=1e-3)


def test_non_uniform_scale_and_morph_weights_are_reported_by_name_and_skipped():
    times = np.array([0.0, 1.0])
    doc, data = _document(
        [
            ("scale", "LINEAR", times, np.array([[1.0, 1.0, 1.0], [2.0, 1.0, 1.0]])),
            ("weights", "LINEAR", times, np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])),
        ],
        nodes=[{"name": "box", "scale": [1, 2, 3]}],
    )
    doc["animations"][0]["samplers"][1]["output"] = doc["animations"][0]["samplers"][0]["output"]
    scene, report = scene_from_asset(parse_document(doc, data))
    text = "\n".join(report.skipped)
    assert "animations[0].channels[0] ('box'): non-uniform scale" in text
    assert "animations[0].channels[1] ('box'): morph target weights" in text
    assert "scale" not in scene.node("box").tracks


# -- bad files --------------------------------------------------------------------------------


def _glb() -> tuple[dict, bytes]:
    times = np.array([0.0, 1.0, 2.0])
    return _document([("translation", "LINEAR", times, np.arange(9.0).reshape(3, 3))])


def _refused(doc: dict, data: bytes) -> str:
    with pytest.raises(GltfError) as caught:
        parse_bytes(pack_glb(doc, data))
    return str(caught.value)


def test_a_truncated_glb_is_refused():
    blob = pack_glb(*_glb())
    for cut in (5, 20, len(blob) - 7):
        with pytest.raises(GltfError, match="truncated"):
            parse_bytes(blob[:cut])


def test_an_output_of_the_wrong_size_names_the_sampler():
    doc, data = _glb()
    doc["accessors"][1]["count"] = 2
    assert _refused(doc, data).startswith(
        "animations[0].samplers[0].output: accessors[1] has 2 values, expected 3, one per key"
    )
    doc, data = _glb()
    doc["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE"
    assert "expected 3 × 3 keys = 9" in _refused(doc, data)
    doc, data = _glb()
    doc["accessors"][1]["count"] = 30
    message = _refused(doc, data)
    assert message.startswith("animations[0].samplers[0].output: accessors[1]")
    assert "need 360 bytes of bufferViews[1], which has 36" in message


def test_times_not_increasing_and_nan_are_refused_with_the_path():
    doc, data = _document([("translation", "LINEAR", np.array([0.0, 1.0, 1.0]), np.ones((3, 3)))])
    assert _refused(doc, data) == (
        "animations[0].samplers[0].input: times not increasing at key 2 (1 then 1)"
    )
    doc, data = _document(
        [("translation", "LINEAR", np.array([0.0, 1.0]), np.array([[0, 0, 0], [np.nan, 0, 0]]))]
    )
    assert _refused(doc, data) == (
        "animations[0].samplers[0].output: accessors[1] has a non-finite value (NaN or "
        "infinity) at row 1"
    )


def test_bad_indices_and_versions_are_refused_with_the_path():
    doc, data = _glb()
    doc["animations"][0]["channels"][0]["target"]["node"] = 7
    assert _refused(doc, data).startswith("animations[0].channels[0].target.node: expected")
    doc, data = _glb()
    doc["asset"]["version"] = "1.0"
    assert _refused(doc, data).startswith("asset.version: expected glTF 2.x")
    doc, data = _glb()
    doc["nodes"][0]["children"] = [0]
    assert _refused(doc, data).startswith("nodes[0].children[0]")
    with pytest.raises(GltfError, match="not JSON"):
        parse_bytes(b"{nope")


def test_a_gltf_with_an_external_buffer_reads_it_from_beside_the_file(tmp_path):
    doc, data = _glb()
    doc = copy.deepcopy(doc)
    doc["buffers"] = [{"byteLength": len(data), "uri": "anim%20data.bin"}]
    (tmp_path / "anim data.bin").write_bytes(data)
    (tmp_path / "a.gltf").write_text(json.dumps(doc))
    scene, _ = import_gltf(tmp_path / "a.gltf")
    assert scene.node("box").tracks["x"].values.tolist() == [0.0, 3.0, 6.0]
    (tmp_path / "anim data.bin").unlink()
    with pytest.raises(GltfError, match=r"^buffers\[0\]\.uri: cannot read"):
        import_gltf(tmp_path / "a.gltf")


def test_the_glb_container_is_little_endian_and_aligned():
    blob = pack_glb(*_glb())
    magic, version, length = struct.unpack_from("<4sII", blob)
    assert (magic, version, length) == (b"glTF", 2, len(blob)) and length % 4 == 0
    json_length = struct.unpack_from("<I", blob, 12)[0]
    assert json_length % 4 == 0


def test_a_key_time_rounds_to_its_flat_side_so_a_jump_is_not_entered_early():
    from core.gltf.sampling import _key_times

    frames = np.array([97.0 - 1 / 9, 97.0, 97.0 + 1 / 9])
    fps = 24.0
    assert float(np.float32(97.0 / fps)) < 97.0 / fps  # the nearest float32 is early: on the ramp
    ramp_after = np.array([[0.0], [0.0], [3.0]])  # a cycle's jump: flat, then the ramp
    step_before = np.array([[0.0], [3.0], [3.0]])  # a step: the ramp, then flat
    late = _key_times(frames, ramp_after, fps)[1]
    early = _key_times(frames, step_before, fps)[1]
    assert late >= 97.0 / fps and early <= 97.0 / fps
    for written in (late, early):
        assert float(np.float32(written)) == written  # a float32, one step from the nearest at most
        assert abs(written - 97.0 / fps) < 2 * np.spacing(np.float32(97.0 / fps))
