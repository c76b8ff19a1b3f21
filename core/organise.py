"""Organising a scene: add an object or the camera, duplicate, delete, rename, re-parent, reorder
(and delete keys where a track loses every key, which removes its channel).

Each operation changes the scene through one ``Scene.arrange`` (all or nothing: a refusal leaves
the scene as it was, with a ValueError naming the object and the reason) and returns the
``core.edits.SceneEdit`` of what it did. An operation never changes an object in place: an object
it changes (a renamed one, a child that gets a new parent name, an object whose look-at target is
renamed) is replaced by a changed copy, so the objects that were in the scene before stay as they
were — the before-state an undo step keeps (``Arrangement``).

Re-parenting keeps the world pose at a given frame, as Blender's "keep transform": the object's
``parent_offset`` O becomes O' = O · P(f) · P'(f)⁻¹ (``core.transform``; P and P' the old and new
parents' world transforms at the frame, the identity for the world), so at that frame nothing
moves, and afterwards the object follows its new parent.

Names of copies follow Blender's: "ball" → "ball.001", "ball.002", …
"""

from __future__ import annotations

import re
from collections.abc import Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

from core import validate
from core.edits import ObjectEdit, SceneEdit, TrackEdit
from core.expressions import Expression, with_object_renamed
from core.orientation import FixedOrientation, LookAtOrientation
from core.scene import Camera, Scene, SceneObject, WorldState
from core.shape import Shape, ShapeKeys
from core.transform import Transform

__all__ = [
    "CHILDREN",
    "Arrangement",
    "add_camera",
    "add_object",
    "add_shape",
    "arrange",
    "arrangements",
    "delete",
    "delete_keys",
    "descendants",
    "duplicate",
    "move",
    "rename",
    "reorder",
    "reparent",
    "unique_name",
    "world_transform",
]

CHILDREN = ("delete", "keep")
"""What ``delete`` does with the children of a deleted object: delete them too, or keep them
(re-parented to the nearest ancestor that stays, keeping their world pose)."""

_NUMBERED = re.compile(r"^(.*)\.(\d{3,})$")


def _nodes(scene: Scene) -> dict[str, SceneObject]:
    return {node.name: node for node in scene.nodes()}


def _node(scene: Scene, name: str, label: str = "name") -> SceneObject:
    if not isinstance(name, str):
        raise ValueError(f"{label}: expected an object name, got {name!r}")
    try:
        return scene.node(name)
    except ValueError:
        raise ValueError(f"{label}: no object named {name!r}") from None


def unique_name(scene: Scene, wanted: str) -> str:
    """wanted if no object or camera has it, else the first free "base.001", "base.002", …
    (a wanted name that already ends in ".NNN" counts on from its base)."""
    validate.name(wanted, "name")
    return _free_name(set(_nodes(scene)), wanted)


def _free_name(taken: Collection[str], wanted: str) -> str:
    if wanted not in taken:
        return wanted
    match = _NUMBERED.match(wanted)
    base = match.group(1) if match and match.group(1) else wanted
    number = 1
    while f"{base}.{number:03d}" in taken:
        number += 1
    return f"{base}.{number:03d}"


def descendants(scene: Scene, name: str) -> list[str]:
    """The names of every object below name in the hierarchy (children first, in scene order)."""
    nodes = _nodes(scene)
    children: dict[str, list[str]] = {}
    for node in nodes.values():
        if node.parent is not None:
            children.setdefault(node.parent, []).append(node.name)
    out: list[str] = []
    stack = list(reversed(children.get(name, [])))
    while stack:
        current = stack.pop()
        out.append(current)
        stack.extend(reversed(children.get(current, [])))
    return out


def world_transform(scene: Scene, name: str, frame: float) -> Transform:
    """The world transform of the object (or camera) called name at frame: its own space (after
    its parent offset and local pose) into the world."""
    _node(scene, name)
    return _world(scene.world_state(validate.finite(frame, "frame")), name)


def _world(state: WorldState, name: str) -> Transform:
    position, orientation = state.poses()[name]
    return Transform(position, orientation, state.scale(name))


class _Spaces:
    """World transforms of parents' spaces at one frame, the scene evaluated once (lazily)."""

    def __init__(self, scene: Scene, frame: float) -> None:
        self._scene, self._frame = scene, frame
        self._state: WorldState | None = None

    def __call__(self, parent: str | None) -> Transform:
        """The world transform of parent's space (the identity for the world)."""
        if parent is None:
            return Transform()
        if self._state is None:
            self._state = self._scene.world_state(self._frame)
        return _world(self._state, parent)


def _rebuilt(scene: Scene, replace: Mapping[str, SceneObject]) -> None:
    """The scene with some nodes replaced (by name), order kept."""
    objects = [replace.get(name, obj) for name, obj in scene.objects.items()]
    camera = scene.camera
    if camera is not None and camera.name in replace:
        swapped = replace[camera.name]
        if not isinstance(swapped, Camera):
            raise ValueError(f"camera: {camera.name!r} must stay a camera")
        camera = swapped
    scene.arrange(objects, camera)


# -- adding -----------------------------------------------------------------------------------


def add_object(scene: Scene, name: str = "object", parent: str | None = None) -> SceneEdit:
    """Add an empty object (at its parent's origin, no animation) called name, or the first free
    "name.001"…, as the last object; the new name is the edit's one ``added``."""
    if parent is not None:
        _node(scene, parent, "parent")
    obj = SceneObject(unique_name(scene, name), parent)
    scene.arrange([*scene.objects.values(), obj], scene.camera)
    return SceneEdit.make(added=(obj.name,))


def add_shape(
    scene: Scene, frame: float, name: str = "shape", parent: str | None = None
) -> SceneEdit:
    """Add an object drawn as its key shape (model "shape") with a first key at frame: a closed
    12-point circle of radius 1 in its own x-y plane (``Shape.circle``), ready to be reshaped
    and keyed again; named and placed as ``add_object``."""
    f = validate.finite(frame, "frame")
    if parent is not None:
        _node(scene, parent, "parent")
    keys = ShapeKeys([f], [Shape.circle()])
    obj = SceneObject(unique_name(scene, name), parent, shape=keys, model="shape")
    scene.arrange([*scene.objects.values(), obj], scene.camera)
    return SceneEdit.make(added=(obj.name,))


def add_camera(scene: Scene, name: str = "camera", parent: str | None = None) -> SceneEdit:
    """Give the scene its camera (a scene has at most one: refused if it has one)."""
    if scene.camera is not None:
        raise ValueError(
            f"camera: the scene has a camera already ({scene.camera.name!r}); a scene has one"
        )
    if parent is not None:
        _node(scene, parent, "parent")
    camera = Camera(unique_name(scene, name), parent)
    scene.arrange(scene.objects.values(), camera)
    return SceneEdit.make(added=(camera.name,))


def duplicate(
    scene: Scene, names: Sequence[str], frame: float, animation: bool = True
) -> SceneEdit:
    """Copy the named objects, each placed right after its original under a free name
    ("ball.001"). A copy keeps its parent (a duplicated parent's copy, if that was duplicated
    too) and its look-at target (likewise). Without animation a copy has no path, tracks or
    orientation mode: it stands still where its original is at frame (its parent offset holds
    that pose). The camera cannot be duplicated (a scene has one). ``added`` lists the copies
    in the order of names."""
    f = validate.finite(frame, "frame")
    if isinstance(names, str):
        raise ValueError(f"names: expected object names, got the string {names!r}")
    chosen: list[str] = []
    for name in names:
        node = _node(scene, name, "names")
        if node is scene.camera:
            raise ValueError(f"names: {name!r} is the camera; a scene has one camera")
        if name not in chosen:
            chosen.append(name)
    if not chosen:
        return SceneEdit()
    taken = set(_nodes(scene))
    copies: dict[str, str] = {}
    for name in chosen:
        copies[name] = _free_name(taken, name)
        taken.add(copies[name])
    made: dict[str, SceneObject] = {}
    spaces = _Spaces(scene, f)
    for name in chosen:
        original = scene.objects[name]
        twin = original.renamed(copies[name])
        if twin.parent in copies:
            twin.parent = copies[twin.parent]
        if not animation:
            # A parent's copy stands where the parent does at f: the same space either way.
            pose = spaces(name)
            space = spaces(original.parent)
            twin.position = None
            twin.tracks = {}
            twin.orientation = FixedOrientation()
            twin.scale = 1.0
            twin.parent_offset = pose.then(space.inverse())
        elif twin.look_at_target in copies:
            mode = twin.orientation
            assert isinstance(mode, LookAtOrientation)
            twin.orientation = mode.retargeted(copies[twin.look_at_target])
        made[name] = twin
    objects: list[SceneObject] = []
    for name, obj in scene.objects.items():
        objects.append(obj)
        if name in made:
            objects.append(made[name])
    scene.arrange(objects, scene.camera)
    return SceneEdit.make(added=tuple(copies[name] for name in chosen))


# -- deleting ---------------------------------------------------------------------------------


def delete(scene: Scene, names: Iterable[str], frame: float, children: str = "delete") -> SceneEdit:
    """Delete the named objects (or the camera). children "delete": their descendants go too;
    "keep": each child that stays is re-parented to its nearest ancestor that stays (the world
    at the top), keeping its world pose at frame. Refused while an object that stays looks at
    one that goes."""
    f = validate.finite(frame, "frame")
    validate.choice(children, CHILDREN, "children")
    if isinstance(names, str):
        raise ValueError(f"names: expected object names, got the string {names!r}")
    going: list[str] = []
    for name in names:
        _node(scene, name, "names")
        if name not in going:
            going.append(name)
    if children == "delete":
        for name in list(going):
            going += [d for d in descendants(scene, name) if d not in going]
    gone = set(going)
    nodes = _nodes(scene)
    lookers = [
        f"{n.name!r} looks at {n.look_at_target!r}"
        for n in nodes.values()
        if n.name not in gone and n.look_at_target in gone
    ]
    if lookers:
        raise ValueError(
            f"names: cannot delete {', '.join(repr(n) for n in going)}: {'; '.join(lookers)} "
            "(give it another orientation first)"
        )
    replace: dict[str, SceneObject] = {}
    edits: dict[str, ObjectEdit] = {}
    spaces = _Spaces(scene, f)
    for node in nodes.values():
        if node.name in gone or node.parent not in gone:
            continue
        above: str | None = node.parent
        while above is not None and above in gone:
            above = nodes[above].parent
        replace[node.name] = _moved(spaces, node, above)
        edits[node.name] = ObjectEdit.make(("parent",))
    objects = [replace.get(n, o) for n, o in scene.objects.items() if n not in gone]
    camera = scene.camera
    if camera is not None:
        camera = None if camera.name in gone else replace.get(camera.name, camera)  # type: ignore[assignment]
    scene.arrange(objects, camera)
    return SceneEdit.make(removed=tuple(going), objects=edits)


def delete_keys(scene: Scene, chosen: Mapping[tuple[str, str], Iterable[int]]) -> SceneEdit:
    """Delete keys of several tracks, (object, channel) → key indices; a track that loses every
    key loses its channel too (as Blender removes an emptied F-curve)."""
    per_object: dict[str, dict[str, list[int]]] = {}
    for (name, channel), rows in chosen.items():
        node = _node(scene, name, "channels")
        track = node.tracks.get(channel)
        if track is None:
            raise ValueError(f"channels: object {name!r} has no track {channel!r}")
        picked = sorted({validate.index(i, len(track), "indices") for i in rows})
        if picked:
            per_object.setdefault(name, {})[channel] = picked
    replace: dict[str, SceneObject] = {}
    edits: dict[str, ObjectEdit] = {}
    for name, channels in per_object.items():
        twin = scene.node(name).copy()
        tracks = dict(twin.tracks)
        records = {}
        parts = set()
        for channel, picked in channels.items():
            track = tracks[channel]
            if len(picked) == len(track):
                records[channel] = TrackEdit.replaced(len(track), 0)
                del tracks[channel]
                parts.add("channels")
            else:
                records[channel] = track.delete_keys(picked)
                parts.add("keys")
        twin.tracks = tracks
        replace[name] = twin
        edits[name] = ObjectEdit.make(parts, records)
    if not replace:
        return SceneEdit()
    _rebuilt(scene, replace)
    return SceneEdit.make(objects=edits)


# -- renaming ---------------------------------------------------------------------------------


def _reading_renamed(obj: SceneObject, old: str, new: str) -> dict[str, Expression]:
    """obj's expressions that read object ``old``, made to read ``new`` (channel → new one)."""
    out: dict[str, Expression] = {}
    for channel, expression in obj.expressions.items():
        moved = with_object_renamed(expression, old, new)
        if moved is not expression:
            out[channel] = moved
    return out


def rename(scene: Scene, old: str, new: str) -> SceneEdit:
    """Rename an object (or the camera): its children's parent, every look-at target naming
    it and every expression reading it follow. Refused if another object has the name (or an
    expression reading it could not write the new one); the same name changes nothing."""
    _node(scene, old, "old")
    if not isinstance(new, str) or not new.strip():
        raise ValueError(f"new: expected a non-empty name, got {new!r}")
    if new != new.strip():
        raise ValueError(f"new: a name cannot start or end with a space, got {new!r}")
    if new == old:
        return SceneEdit()
    if new in _nodes(scene):
        raise ValueError(f"new: the name {new!r} is already taken by another object")
    replace: dict[str, SceneObject] = {}
    edits: dict[str, ObjectEdit] = {}
    for node in scene.nodes():
        if node.name == old:
            continue
        parts: list[str] = []
        changed = node
        if node.parent == old:
            changed = node.copy()
            changed.parent = new
            parts.append("parent")
        if node.look_at_target == old:
            changed = changed if parts else node.copy()
            mode = changed.orientation
            assert isinstance(mode, LookAtOrientation)
            changed.orientation = mode.retargeted(new)
            parts.append("orientation")
        read = _reading_renamed(changed, old, new)
        if read:
            changed = changed if parts else node.copy()
            changed.expressions = {**changed.expressions, **read}
            parts.append("channels")
        if parts:
            replace[node.name] = changed
            records = {channel: TrackEdit.replaced(0, 0) for channel in read}
            edits[node.name] = ObjectEdit.make(parts, records)
    renamed = scene.node(old).renamed(new)
    read = _reading_renamed(renamed, old, new)  # its own expressions may read it too
    if read:
        renamed.expressions = {**renamed.expressions, **read}
    objects = [
        renamed if name == old else replace.get(name, obj) for name, obj in scene.objects.items()
    ]
    camera = scene.camera
    if camera is not None:
        camera = renamed if camera.name == old else replace.get(camera.name, camera)  # type: ignore[assignment]
    scene.arrange(objects, camera)
    return SceneEdit.make(renamed={old: new}, objects=edits)


# -- re-parenting and order -------------------------------------------------------------------


def _moved(spaces: _Spaces, node: SceneObject, parent: str | None) -> SceneObject:
    """A copy of node under parent, its offset changed so its world pose at the frame of
    ``spaces`` stays."""
    before = spaces(node.parent)
    after = spaces(parent)
    out = node.copy()
    out.parent = parent
    out.parent_offset = node.parent_offset.then(before).then(after.inverse())
    return out


def reparent(
    scene: Scene, name: str, parent: str | None, frame: float, keep_transform: bool = True
) -> SceneEdit:
    """Give an object a new parent (None: the world). keep_transform: its world pose at frame
    stays (module doc); else its own pose is kept, now in the new parent's space. Refused if
    the new parent is the object or one of its descendants."""
    f = validate.finite(frame, "frame")
    node = _node(scene, name)
    if parent is not None:
        _node(scene, parent, "parent")
        if parent == name:
            raise ValueError(f"parent: {name!r} cannot be its own parent")
        if parent in descendants(scene, name):
            raise ValueError(f"parent: {parent!r} is below {name!r} in the hierarchy")
    if parent == node.parent:
        return SceneEdit()
    if keep_transform:
        moved = _moved(_Spaces(scene, f), node, parent)
    else:
        moved = node.copy()
        moved.parent = parent
    _rebuilt(scene, {name: moved})
    return SceneEdit.make(objects={name: ObjectEdit.make(("parent",))})


def move(
    scene: Scene,
    names: Sequence[str],
    parent: str | None,
    frame: float,
    index: int | None = None,
    keep_transform: bool = True,
) -> SceneEdit:
    """Re-parent several objects at once (what dropping them in an outliner does), each keeping
    its world pose at frame (``reparent``), and with index given put them, in the order of
    names, at that position among the other objects. Refused if parent is one of them or below
    one of them."""
    f = validate.finite(frame, "frame")
    if isinstance(names, str):
        raise ValueError(f"names: expected object names, got the string {names!r}")
    chosen = list(dict.fromkeys(names))
    nodes = [_node(scene, name, "names") for name in chosen]
    if parent is not None:
        _node(scene, parent, "parent")
        for name in chosen:
            if parent == name or parent in descendants(scene, name):
                raise ValueError(f"parent: {parent!r} is {name!r} or below it in the hierarchy")
    if index is not None and any(node is scene.camera for node in nodes):
        raise ValueError("names: the camera has no place among the objects")
    replace: dict[str, SceneObject] = {}
    edits: dict[str, ObjectEdit] = {}
    spaces = _Spaces(scene, f)
    for node in nodes:
        if node.parent == parent:
            continue
        if keep_transform:
            replace[node.name] = _moved(spaces, node, parent)
        else:
            replace[node.name] = node.copy()
            replace[node.name].parent = parent
        edits[node.name] = ObjectEdit.make(("parent",))
    order = list(scene.objects)
    if index is not None:
        rest = [name for name in order if name not in chosen]
        at = validate.index(index, len(rest) + 1, "index")
        order = [*rest[:at], *chosen, *rest[at:]]
    reordered = order != list(scene.objects)
    if not edits and not reordered:
        return SceneEdit()
    objects = [replace.get(name, scene.objects[name]) for name in order]
    camera = scene.camera
    if camera is not None and camera.name in replace:
        camera = replace[camera.name]  # type: ignore[assignment]
    scene.arrange(objects, camera)
    return SceneEdit.make(reordered=reordered, objects=edits)


def reorder(scene: Scene, name: str, index: int) -> SceneEdit:
    """Move an object to position index among the scene's objects (the camera has none)."""
    node = _node(scene, name)
    if node is scene.camera:
        raise ValueError(f"name: {name!r} is the camera; it has no place among the objects")
    names = list(scene.objects)
    at = validate.index(index, len(names), "index")
    if names.index(name) == at:
        return SceneEdit()
    names.remove(name)
    names.insert(at, name)
    scene.arrange([scene.objects[n] for n in names], scene.camera)
    return SceneEdit.make(reordered=True)


# -- undo: what a scene holds, by identity ------------------------------------------------------


@dataclass(frozen=True)
class Arrangement:
    """The scene's objects (names in order) and camera at one moment, with snapshots of the
    nodes that differ from the other side of an edit (``arrangements``); the other nodes are the
    live ones of those names."""

    objects: tuple[str, ...]
    camera: str | None
    states: Mapping[str, SceneObject] = field(default_factory=lambda: MappingProxyType({}))


def arrangements(
    before: Sequence[SceneObject], camera_before: Camera | None, scene: Scene
) -> tuple[Arrangement, Arrangement]:
    """The before- and after-arrangements of an organising edit: ``before`` the scene's objects
    (the instances) and camera before it, the scene as it is now. A node in both by identity
    is unchanged; the others are kept as snapshots (the after-side ones copied: they are live)."""
    old = [*before, *([] if camera_before is None else [camera_before])]
    new = scene.nodes()
    kept = {id(n) for n in old} & {id(n) for n in new}
    first = Arrangement(
        tuple(n.name for n in before),
        None if camera_before is None else camera_before.name,
        MappingProxyType({n.name: n for n in old if id(n) not in kept}),
    )
    camera = scene.camera
    second = Arrangement(
        tuple(scene.objects),
        None if camera is None else camera.name,
        MappingProxyType({n.name: n.copy() for n in new if id(n) not in kept}),
    )
    return first, second


def arrange(scene: Scene, arrangement: Arrangement) -> None:
    """Put an arrangement into the scene: its snapshots copied in, the other nodes kept live."""
    nodes = _nodes(scene)

    def node(name: str) -> SceneObject:
        state = arrangement.states.get(name)
        if state is not None:
            return state.copy()
        if name not in nodes:
            raise ValueError(f"arrangement: the scene has no object {name!r} to keep")
        return nodes[name]

    camera = None if arrangement.camera is None else node(arrangement.camera)
    if camera is not None and not isinstance(camera, Camera):
        raise ValueError(f"arrangement: {arrangement.camera!r} is not a camera")
    scene.arrange([node(name) for name in arrangement.objects], camera)
