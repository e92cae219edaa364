"""Where the scripts on the vendors' SDKs find the C++ node they start (standard library only)."""
import os
import shutil


def find_node(name, given=None):
    """The executable `name`: `given` (--node), else this checkout's build/bin, else on PATH;
    LookupError with the one line to print when there is none."""
    if given:
        return given
    built = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "bin", name)
    if os.access(built, os.X_OK):
        return os.path.normpath(built)
    found = shutil.which(name)
    if not found:
        raise LookupError(f"{name} not found: build the project (build/bin) or give --node")
    return found
