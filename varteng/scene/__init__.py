"""Bodies and their files: the scene graph, V-ART scene XML, OBJ meshes, compiled skeletons,
forward kinematics and the built-in humanoid. Knows nothing of time or OpenGL."""

from .humanoid import humanoid, humanoid_path
from .model import (
    Bezier,
    Camera,
    Cylinder,
    Dof,
    GltfMesh,
    Joint,
    Light,
    Material,
    MeshObject,
    Modifier,
    Node,
    Scene,
    Sphere,
    Transform,
)
from .obj import Mesh, read_obj
from .reader import check_scene, load_scene
from .skeleton import Attachment, Skeleton, dof_slot
from .writer import save_scene

__all__ = [
    "Attachment", "Bezier", "Camera", "Cylinder", "Dof", "GltfMesh", "Joint", "Light", "Material", "Mesh", "MeshObject",
    "Modifier", "Node", "Scene", "Skeleton", "Sphere", "Transform", "check_scene", "dof_slot", "humanoid",
    "humanoid_path", "load_scene", "read_obj", "save_scene",
]
