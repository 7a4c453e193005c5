"""Where the package's own files are: the data folder and the robot families' xacro models."""

from __future__ import annotations

from pathlib import Path

from hexa_pin.errors import ModelFileError

#: The `hexa_pin` package folder, and its data (the shipped tasks, the explorer's page, the
#: xacro models as installed).
PACKAGE_DIR = Path(__file__).resolve().parents[1]
DATA_DIR = PACKAGE_DIR / "data"


def model_file(name: str) -> Path:
    """A family's xacro model: `models/NAME` of a source checkout, else the package's data.

    Args:
        name: the file's name, e.g. "hexa.urdf.xacro".

    Returns:
        the model's path.

    Raises:
        ModelFileError: it is in neither place (a broken install).
    """
    for candidate in (PACKAGE_DIR.parent / "models" / name, DATA_DIR / name):
        if candidate.is_file():
            return candidate
    raise ModelFileError(f"{name} not found beside the hexa_pin package (looked in models/ "
                         "and hexa_pin/data/); reinstall hexa-pin")
