"""The COCO-keypoints export of a dataset (``OUT/coco.json``), for tools that read that format.

``images``: one per frame (``file_name`` relative to the dataset folder, e.g.
``shard-00000/000000.png``); ``annotations``: one per body in a frame, with ``keypoints`` as
COCO's flat ``[x1, y1, v1, x2, …]`` (v: 0 outside the image, 1 hidden, 2 visible; x, y are 0
where v is 0, as COCO asks), ``num_keypoints`` (v > 0), ``bbox`` [x, y, w, h] and ``area`` of the
body's visible pixels (from the mask); ``categories``: one per scene of the spec, its
``keypoints`` the joint names and ``skeleton`` the bones (1-based joint pairs, parent → child).
"""

from __future__ import annotations

from pathlib import Path


def coco_export(records: list[dict], library) -> dict:
    """The COCO dict of ``records`` (label records in frame order, each with its ``shard``)."""
    categories = []
    for i, s in enumerate(library.scenes):
        sk = s.scene.skeleton
        name = Path(s.scene.path).stem if s.scene.path else "humanoid"
        bones = [[int(p) + 1, j + 1] for j, p in enumerate(sk.parent) if p >= 0]
        categories.append({"id": i + 1, "name": name, "supercategory": "body",
                           "keypoints": list(sk.joint_names), "skeleton": bones})
    images, annotations = [], []
    for n, rec in enumerate(records):
        image_id = n + 1
        w, h = rec["size"]
        images.append({"id": image_id, "file_name": f"{rec['shard']}/{rec['frame']}.png", "width": w, "height": h})
        for b, kp in enumerate(rec["keypoints_2d"]):
            flat: list[float] = []
            for x, y, v in kp:
                flat += [x, y, int(v)] if v > 0 else [0, 0, 0]
            body = rec["bodies"][b]
            annotations.append({"id": len(annotations) + 1, "image_id": image_id, "category_id": rec["scene"] + 1,
                                "keypoints": flat, "num_keypoints": sum(1 for p in kp if p[2] > 0),
                                "bbox": body["bbox"], "area": body["area"], "iscrowd": 0})
    return {"info": {"description": "varteng synthetic dataset", "version": "1"},
            "images": images, "annotations": annotations, "categories": categories}
