"""Pictures of a model: still images of poses (:mod:`.images`), MP4s of runs (:mod:`.video`) and the
interactive viewer (:mod:`.viewer`).

Rendering needs an OpenGL context. Without a display MuJoCo must be told to use EGL before it is
first imported: :func:`upexdyn_mj.pictures.gl.prefer_headless` does so, and importing ``upexdyn_mj``
calls it. This package imports nothing itself, so that holds.
"""
