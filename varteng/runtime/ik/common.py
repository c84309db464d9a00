"""What every IK solver shares, in three modules: :mod:`.backends` (the Python-float and array
backends and the component kinematics both run), :mod:`.chain` (chain compilation, names,
poses and targets) and :mod:`.loop` (the solver loop, restarts and the result types). This
module re-exports them under their old import path."""

from .backends import (
    ARRAY,
    IDENT,
    SCALAR,
    TAU,
    DofGeom,
    apply_dof,
    compose,
    dof_centre,
    dof_centre_rate,
    dof_geoms,
    matrix_tuple,
    rotate_about,
    transform_point,
    tuple_matrix,
)
from .chain import (
    Chain,
    as_points,
    as_pose,
    chain_ids,
    clamp_pose,
    default_chain,
    effector_point,
    get_chain,
    joint_id,
    local_point,
    rest_world,
    skeleton_cache,
)
from .loop import PROGRESS, STALL, WINDOW, Attempt, Body, IKResult, halton, multistart, run

__all__ = ["ARRAY", "IDENT", "PROGRESS", "SCALAR", "STALL", "TAU", "WINDOW", "Attempt", "Body", "Chain",
           "DofGeom", "IKResult", "apply_dof", "as_points", "as_pose", "chain_ids", "clamp_pose", "compose",
           "default_chain", "dof_centre", "dof_centre_rate", "dof_geoms", "effector_point", "get_chain",
           "halton", "joint_id", "local_point", "matrix_tuple", "multistart", "rest_world", "rotate_about",
           "run", "skeleton_cache", "transform_point", "tuple_matrix"]
