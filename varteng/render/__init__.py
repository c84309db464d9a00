"""moderngl rendering: an offscreen EGL or GLFW window surface, GPU meshes, the instanced body
renderer, an orbit camera and frame capture. Draws world matrices; knows nothing of actions."""

from .camera import MatrixCamera, OrbitCamera
from .capture import contact_sheet, save_image, write_video
from .context import Offscreen, Surface, Window, check_size, parse_size
from .picking import Picker, project, unproject
from .renderer import FrameInfo, FrameStats, Renderer, grid_placement

__all__ = [
    "FrameInfo", "FrameStats", "MatrixCamera", "Offscreen", "OrbitCamera", "Picker", "Renderer", "Surface",
    "Window", "check_size", "contact_sheet", "grid_placement", "parse_size", "project", "save_image", "unproject",
    "write_video",
]
