"""Peak memory of one benchmark job, measured in the worker that runs it.

Linux keeps a process's peak resident set (VmHWM in /proc/self/status) and lets the
process reset it to the current size by writing "5" to /proc/self/clear_refs, so each
job of a long-lived worker gets its own peak: reset before the plan, read after it.
Where that reset is not allowed (another kernel, a locked-down container) the peak is
``resource.getrusage``'s ru_maxrss, the process's peak since it started, which is still
an upper bound of the job's. Both include the worker's baseline (Python, numpy, the
loaded map), which is what a user's process needs too.
"""
from __future__ import annotations

import resource
import sys

_CLEAR_REFS = "/proc/self/clear_refs"
_STATUS = "/proc/self/status"


def reset_peak() -> bool:
    """Reset the peak resident set to the current one; False when the kernel refuses."""
    try:
        with open(_CLEAR_REFS, "w", encoding="ascii") as f:
            f.write("5")
        return True
    except OSError:
        return False


def _vm_hwm_kib() -> float | None:
    try:
        with open(_STATUS, encoding="ascii") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return float(line.split()[1])
    except (OSError, ValueError, IndexError):
        pass
    return None


def peak_mib() -> float:
    """The process's peak resident set in MiB since the last ``reset_peak`` (or start)."""
    kib = _vm_hwm_kib()
    if kib is None:
        maxrss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        kib = maxrss / 1024.0 if sys.platform == "darwin" else float(maxrss)   # macOS: bytes
    return kib / 1024.0
