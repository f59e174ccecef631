"""Atomic file output: write to a temporary name in the target folder, then rename.

A failed or interrupted run therefore never leaves a half-written file under the final name.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale_staging(path: str | os.PathLike) -> list[Path]:
    """Remove the hidden staging entries (``.NAME.PID.*.part`` / ``.old``) that a killed run of
    another, no longer running process left beside ``path``; return what was removed."""
    p = Path(path)
    removed = []
    if not p.parent.is_dir():
        return removed
    for entry in p.parent.glob(f".{p.name}.*"):
        parts = entry.name[len(p.name) + 2:].split(".")
        if len(parts) < 2 or not parts[0].isdigit() or parts[-1] not in ("part", "old"):
            continue
        if int(parts[0]) == os.getpid() or _pid_alive(int(parts[0])):
            continue
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry, onerror=_make_writable_and_retry)
        else:
            entry.unlink(missing_ok=True)
        removed.append(entry)
    return removed


def _prefix(p: Path) -> str:
    return f".{p.name}.{os.getpid()}."


@contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success only.

    The file gets the permissions a plain write would give (0666 less the umask), not
    ``mkstemp``'s 0600; stale temporaries of killed runs are removed first.
    """
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_staging(p)
    fd, tmp = tempfile.mkstemp(prefix=_prefix(p), suffix=".part", dir=p.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.chmod(tmp_path, 0o666 & ~_umask())
        os.replace(tmp_path, p)
    finally:
        tmp_path.unlink(missing_ok=True)


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write UTF-8 text atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def strict_json(obj: Any) -> Any:
    """``obj`` with every non-finite float (NaN, ±inf) replaced by None: strict JSON has no NaN token
    (a result that is not a number is ``null``; an unstable loop is said in words by its writer)."""
    import math

    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: strict_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [strict_json(v) for v in obj]
    if hasattr(obj, "item") and hasattr(obj, "dtype"):  # a numpy scalar
        return strict_json(obj.item())
    return obj


def write_json_atomic(path: str | os.PathLike, obj: Any) -> Path:
    """Write strict JSON (indented, UTF-8; NaN and inf as null) atomically."""
    return write_text_atomic(path, json.dumps(strict_json(obj), indent=2, ensure_ascii=False, allow_nan=False) + "\n")


def write_netcdf_atomic(ds: Any, path: str | os.PathLike, encoding: dict | None = None) -> Path:
    """Write an xarray Dataset to NetCDF (h5netcdf engine) atomically, with ``encoding`` (per
    variable: compression, dtype)."""
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf", encoding=encoding)
    return Path(path)


def write_figure_atomic(fig: Any, path: str | os.PathLike, **kwargs: Any) -> Path:
    """Save a matplotlib figure as PNG atomically."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", **kwargs)
    return Path(path)


def check_output_folder(path: str | os.PathLike) -> Path:
    """Refuse, before any computation, an output folder that cannot be written or replaced.

    Raises
    ------
    OutputError  one line naming the path and why.
    """
    from .errors import OutputError

    dest = Path(path)
    if dest.exists() and not dest.is_dir():
        raise OutputError(f"--out {str(dest)!r} is not allowed: it exists and is not a folder")
    parent = dest.parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir() or not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"--out {str(dest)!r} is not allowed: {str(parent)!r} is not writable")
    if dest.is_dir() and not written_by_semisub(dest):
        raise OutputError(
            f"--out {str(dest)!r} is not allowed: it holds files semisub did not write, and the whole "
            "folder is replaced: choose a new or empty folder")
    return dest


MARKER = ".semisub"
"""The file every output folder carries, so that a later run replaces only what semisub wrote."""

_OUTPUTS = ("results.nc", "evaluation.nc", "summary.json", "report.md", "hydro.nc", "export.nc",
            "export.mat", "export.json", "sweep.nc")


def written_by_semisub(folder: Path) -> bool:
    """Empty, or carries :data:`MARKER` (or an output of a version before it)."""
    entries = [p.name for p in folder.iterdir()]
    return not entries or MARKER in entries or any(n in entries for n in _OUTPUTS)


@contextmanager
def atomic_directory(path: str | os.PathLike) -> Iterator[Path]:
    """Build a directory in a hidden sibling, then swap it for ``path`` as a whole.

    The old folder (if any) is renamed aside, the new one renamed into place, and only then is
    the old one deleted: a reader sees the old set or the new set, never a mix, whatever the
    old folder contains (read-only entries included).  On failure or interrupt nothing under
    ``path`` changes; staging left by a killed run is removed by the next one.
    """
    dest = check_output_folder(path)
    dest.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_staging(dest)
    staging = Path(tempfile.mkdtemp(prefix=_prefix(dest), suffix=".part", dir=dest.parent))
    try:
        yield staging
        (staging / MARKER).write_text("written by semisub; the next run replaces this folder as a whole\n",
                                      encoding="utf-8")
        os.chmod(staging, 0o777 & ~_umask())
        old = None
        if dest.exists() and any(dest.iterdir()):
            import sys

            print(f"semisub: replacing {dest}", file=sys.stderr)
        if dest.exists():
            old = Path(tempfile.mkdtemp(prefix=_prefix(dest), suffix=".old", dir=dest.parent))
            os.rmdir(old)
            os.replace(dest, old)
        try:
            os.replace(staging, dest)
        except OSError:
            if old is not None:
                os.replace(old, dest)
            raise
        if old is not None:
            shutil.rmtree(old, onerror=_make_writable_and_retry)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _make_writable_and_retry(func, path, _exc) -> None:
    """rmtree's error handler: a read-only entry in the old output is made writable, then removed."""
    parent = os.path.dirname(path)
    try:
        os.chmod(parent, 0o700)
        os.chmod(path, 0o700)
        func(path)
    except OSError:
        pass  # left as a hidden .old entry; the next run removes it
