"""OpenSim 4.6's wrap objects, compiled: each ``wrap_<kind>`` is its ``WrapObject::wrapLine``.

Every function has the signature of :data:`upexdyn_mj.runtime.wraps.common.WRAP_SIGNATURE` and is
checked against OpenSim 4.6 itself in ``tests/test_wrap_<kind>.py``.
"""
