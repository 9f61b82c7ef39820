"""matplotlib without writes outside the output folder, and without its log on stderr.

On first import matplotlib builds a font cache in its config folder (``~/.cache/matplotlib``
or ``MPLCONFIGDIR``). Unless the user chose that folder, swept points it at a private
temporary one, removed when the process exits, before matplotlib is first imported. Its
logged warnings (a cache it could not save) are not swept's one-line messages: only errors
pass.
"""

from __future__ import annotations

import atexit
import logging
import os
import shutil
import sys
import tempfile


def private_config() -> None:
    """Set ``MPLCONFIGDIR`` to a private temporary folder if unset and matplotlib unloaded."""
    logging.getLogger("matplotlib").setLevel(logging.ERROR)
    if os.environ.get("MPLCONFIGDIR") or "matplotlib" in sys.modules:
        return
    folder = tempfile.mkdtemp(prefix="swept-matplotlib-")
    atexit.register(shutil.rmtree, folder, ignore_errors=True)
    os.environ["MPLCONFIGDIR"] = folder
