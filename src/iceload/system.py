"""Facts about the machine that the checks before allocating need."""
from __future__ import annotations

import os


def physical_memory() -> float | None:
    """Bytes of physical memory, or None where the platform does not say."""
    try:
        return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def available_memory() -> float | None:
    """Bytes of memory available to a new process now (Linux MemAvailable: free plus what the
    kernel can reclaim), else the free pages, else the physical memory, else None."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except (OSError, ValueError, IndexError):
        pass
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return physical_memory()


def free_disk(path) -> float | None:
    """Free bytes on the disk that holds ``path`` (or the nearest folder above it that
    exists), or None where it cannot be told."""
    import shutil
    try:
        return float(shutil.disk_usage(nearest_existing(path)).free)
    except OSError:
        return None


def nearest_existing(path):
    """``path`` made absolute, or the nearest folder above it that exists."""
    from pathlib import Path
    p = Path(path).absolute()
    while not p.exists() and p != p.parent:
        p = p.parent
    return p
