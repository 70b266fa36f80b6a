"""Deleting many elements of an ``MjSpec`` at once.

``MjSpec.delete`` of one joint, site or equality rebuilds the spec's element lists and name maps
(``mjs_delete``: O(model size), about 2 ms in a 50-muscle model), so leaving out hundreds of elements one
at a time costs seconds. A frame's deletion takes everything in it, and every element that refers to what
it took (an equality of a deleted joint, a tendon of a deleted site, an actuator of that tendon), in one
pass. :func:`delete_together` puts the elements into one frame per body (a frame holds elements of its own
body only) and deletes the frames.
"""

from __future__ import annotations

from collections.abc import Iterable

import mujoco

__all__ = ["delete_together", "TreeElement"]

TreeElement = mujoco.MjsJoint | mujoco.MjsSite | mujoco.MjsGeom | mujoco.MjsBody


def delete_together(spec: mujoco.MjSpec, elements: Iterable[TreeElement]) -> None:
    """Delete ``elements`` (joints, sites, geoms, bodies with their subtrees) of ``spec``, and with them every
    equality, tendon, actuator, sensor and contact pair or exclusion that refers to one of them (as
    ``MjSpec.delete`` of a body does), in one deletion per body they are on.

    An element already in a frame of the converter's would take that frame's pose with it; the converter
    puts nothing in frames, and such an element is refused.
    """
    by_body: dict[str, list[TreeElement]] = {}
    for element in elements:
        if element.frame is not None:
            raise AssertionError(f"{element.name!r} is in a frame already: delete it on its own")
        by_body.setdefault(element.parent.name, []).append(element)
    frames = []
    for group in by_body.values():
        frame = group[0].parent.add_frame()
        for element in group:
            element.set_frame(frame)
        frames.append((len(group), frame))
    # a deletion costs as much as the model it is made in: the largest first leave the rest a smaller one
    for _, frame in sorted(frames, key=lambda pair: -pair[0]):
        spec.delete(frame)
