"""OpenSim 4.6's GeometryPath in the runtime: each muscle's path, length and moment arms as OpenSim computes them."""
