"""The compiled inner loop (numba): `lanes` are its building blocks, `kernel` the pose kernel.

Nothing here imports the settings or geometry classes; `hexa_pin.indices.fast` unpacks them.
"""
