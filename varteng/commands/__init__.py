"""One module per ``varteng`` subcommand; each has ``register(subparsers)`` and sets ``func``.

:data:`SUMMARY` is the one place each command's one-line help is written: ``varteng --help``
lists it without importing any command module (so it answers at once), and each module's
``register`` passes the same text to argparse.
"""

SUMMARY: dict[str, str] = {
    "info": "print a scene's graph as a tree (joints with their DOFs)",
    "validate": "check scene and action files (schema and meaning)",
    "convert": "convert an action between the joint-mover and keyframe formats",
    "bake": "bake an action to per-frame poses (.npz)",
    "render": "render a scene playing actions to a PNG, MP4 or GIF (headless)",
    "play": "play a scene's actions in a window (the editor's keys: space, arrows, Home, S; H for help)",
    "demo": "render the humanoid walking to out/walk.mp4 and out/walk.png",
    "ik": "move a joint chain so an effector reaches a point; write the pose",
    "bench": "run the benchmark suite (benchmarks/) and print its table",
    "edit": "edit an action in a window (3D view, joint panel, timeline, curves)",
    "plot": "plot an action's DOF curves to a PNG (one panel per joint)",
    "export": "write a scene and its actions as a glTF 2.0 binary (.glb)",
    "view": "play a .glb in the browser (three.js page on 127.0.0.1)",
    "dataset": "render a labelled dataset from a TOML spec (or: dataset preview OUT -o PNG)",
    "retarget": "put a capture (BVH, glTF) on a V-ART body: a keyframe action within "
                "its joint limits",
    "reduce": "remove keys of a keyframe action within a world-space error bound",
}
