"""glTF 2.0 export and import (pure numpy, no Qt).

``convert`` is the one place where the two conventions meet; ``export`` writes a scene,
``reader`` reads and checks a file, ``import_`` turns a file into a scene, ``sampling`` fits and
measures the animation samplers, ``interpolate`` evaluates them as the specification says.
"""

from core.gltf.export import (
    DEFAULT_ROTATION_TOLERANCE,
    DEFAULT_TOLERANCE,
    SAMPLINGS,
    ChannelFidelity,
    GltfExport,
    export_scene,
    write_export,
)
from core.gltf.import_ import DEFAULT_FPS, ImportedChannel, ImportReport, import_gltf
from core.gltf.reader import GltfError, read_gltf

__all__ = [
    "DEFAULT_FPS",
    "DEFAULT_ROTATION_TOLERANCE",
    "DEFAULT_TOLERANCE",
    "SAMPLINGS",
    "ChannelFidelity",
    "GltfError",
    "GltfExport",
    "ImportReport",
    "ImportedChannel",
    "export_scene",
    "import_gltf",
    "read_gltf",
    "write_export",
]
