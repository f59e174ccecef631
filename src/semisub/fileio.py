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


def fortran_float(text: str) -> float:
    """A number as text files of this field write it (Fortran's ``1.5D+03`` included)."""
    return float(text.replace("D", "E").replace("d", "e"))


def is_number(text: str) -> bool:
    """Whether :func:`fortran_float` reads ``text`` (a header is a line with no number in it)."""
    try:
        fortran_float(text)
    except ValueError:
        return False
    return True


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
    from .errors import OutputError

    p = Path(path)
    if p.is_dir():  # refused before anything is computed into it, and named as itself, not its temporary
        raise OutputError(f"{str(p)!r} cannot be written: a folder is there; remove or rename it, or choose "
                          "another --out")
    p.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_staging(p)
    fd, tmp = tempfile.mkstemp(prefix=_prefix(p), suffix=".part", dir=p.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.chmod(tmp_path, 0o666 & ~_umask())
        try:
            os.replace(tmp_path, p)
        except OSError as exc:
            raise OutputError(f"{str(p)!r} cannot be written: {exc.strerror or exc}") from None
    finally:
        tmp_path.unlink(missing_ok=True)


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write UTF-8 text atomically (a full disk is one :class:`OutputError` line)."""
    data = text.encode("utf-8")
    check_free_space(path, len(data))
    with atomic_path(path) as tmp:
        try:
            tmp.write_bytes(data)
        except OSError as exc:
            from .errors import OutputError

            raise OutputError(f"{str(path)!r} cannot be written: {exc.strerror or exc}") from None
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


SPACE_MARGIN = 16 * 2**20
"""[bytes] Free space kept beyond an output's estimated size."""


def check_free_space(path: str | os.PathLike, size: float) -> None:
    """Refuse, before writing, an output of ``size`` bytes that the disk under ``path`` cannot hold:
    HDF5 on a full disk may crash the process instead of raising."""
    from .errors import OutputError

    folder = Path(path).parent
    while not folder.exists():
        folder = folder.parent
    free = shutil.disk_usage(folder).free
    if free < size + SPACE_MARGIN:
        raise OutputError(f"{str(path)!r} cannot be written: it needs about {_size(size)} and semisub keeps "
                          f"{_size(SPACE_MARGIN)} free beside it, but only {_size(free)} are free on that disk; free "
                          "some space or choose another --out")


def _size(n: float) -> str:
    """A byte count as a reader takes it in: ``812 B``, ``3.4 KiB``, ``16 MiB``, ``2.1 GiB``."""
    for unit, scale in (("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{int(n)} B"


def write_netcdf_atomic(ds: Any, path: str | os.PathLike, encoding: dict | None = None) -> Path:
    """Write an xarray Dataset to NetCDF (h5netcdf engine) atomically, with ``encoding`` (per
    variable: compression, dtype), after checking the disk holds its uncompressed size."""
    check_free_space(path, float(ds.nbytes))
    with atomic_path(path) as tmp:
        try:
            ds.to_netcdf(tmp, engine="h5netcdf", encoding=encoding)
        except OSError as exc:
            from .errors import OutputError

            raise OutputError(f"{str(path)!r} cannot be written: {exc.strerror or exc}") from None
    return Path(path)


def write_figure_atomic(fig: Any, path: str | os.PathLike, **kwargs: Any) -> Path:
    """Save a matplotlib figure as PNG atomically."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", **kwargs)
    return Path(path)


def check_output_folder(path: str | os.PathLike, command: str | None = None) -> Path:
    """Refuse, before any computation, an output folder that cannot be written or replaced, and lock it.

    One folder rule for every command: a folder is replaced (or, by ``sweep``, added to) only by the
    command that wrote it (:func:`folder_owner`); a second process writing the same folder is refused
    (:func:`lock_output`).  ``command``: the writing command (``run``, ``hydro``, ``evaluate``,
    ``export``, ``sweep``); None: any command but ``sweep``.

    Raises
    ------
    OutputError  one line naming the path and why.
    """
    from .errors import OutputError

    dest = Path(path)
    _check_folder(dest)
    owner = folder_owner(dest) if dest.is_dir() else None
    command = command or "run"
    if owner is not None and owner != command and not (owner == "unknown" and command != "sweep"):
        what = ("a `semisub sweep` folder: its cases/ are the resumable work of the sweep" if owner == "sweep"
                else "the output of an earlier semisub command" if owner == "unknown"
                else f"the output of `semisub {owner}`")
        raise OutputError(f"--out {str(dest)!r} is not allowed: it holds {what}, which `semisub {command}` would "
                          "replace; choose another folder (or remove that one first)")
    lock_output(dest)
    return dest


def folder_owner(folder: Path) -> str | None:
    """The command that wrote ``folder`` (from its :data:`MARKER`; an older folder by what it holds:
    ``sweep`` or ``unknown``), or None for an empty folder."""
    marker = folder / MARKER
    if marker.is_file():
        words = marker.read_text(encoding="utf-8", errors="replace").split()
        if len(words) >= 3 and words[:2] == ["written", "by"] and words[2] == "semisub" and len(words) > 3 \
                and words[3].rstrip(";:,") in COMMANDS:
            return words[3].rstrip(";:,")
    if (folder / "cases").is_dir() or (folder / "sweep.nc").is_file():
        return "sweep"
    if folder.is_dir() and any(folder.iterdir()):
        return "unknown"  # a semisub folder of a version before the command was recorded
    return None


COMMANDS = ("run", "hydro", "evaluate", "export", "sweep")
_LOCKS: dict[str, int] = {}


def lock_output(dest: Path) -> None:
    """Hold an exclusive lock on ``dest`` for the rest of this process (``.NAME.lock`` beside it);
    a second process asking for the same folder is refused in one line."""
    import fcntl

    from .errors import OutputError

    key = str(dest.resolve())
    if key in _LOCKS:
        return
    dest.parent.mkdir(parents=True, exist_ok=True)
    lock = dest.parent / f".{dest.name}.lock"
    while True:
        fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o666 & ~_umask())
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            holder = lock.read_text(errors="replace").strip() if lock.is_file() else "?"
            raise OutputError(f"--out {str(dest)!r} is not allowed: another semisub process ({holder}) is writing it; "
                              "wait for it or choose another folder") from None
        try:
            same = os.stat(lock).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)  # the holder removed the file while we opened it: lock the new one
    os.ftruncate(fd, 0)
    os.write(fd, f"pid {os.getpid()}".encode())
    _LOCKS[key] = fd
    if len(_LOCKS) == 1:
        import atexit

        atexit.register(_release_all)


def release_output(dest: Path) -> None:
    """Give up this process's lock on ``dest`` (its lock file removed); nothing if it holds none."""
    key = str(Path(dest).resolve())
    fd = _LOCKS.pop(key, None)
    if fd is None:
        return
    try:
        lock = Path(key).parent / f".{Path(key).name}.lock"
        if lock.is_file() and os.stat(lock).st_ino == os.fstat(fd).st_ino:
            lock.unlink()
    except OSError:
        pass
    finally:
        os.close(fd)


def _release_all() -> None:
    for key in list(_LOCKS):
        release_output(Path(key))


def _check_folder(dest: Path) -> None:
    from .errors import OutputError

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


MARKER = ".semisub"
"""The file every output folder carries, so that a later run replaces only what semisub wrote."""

_OUTPUTS = ("results.nc", "evaluation.nc", "summary.json", "report.md", "hydro.nc", "export.nc",
            "export.mat", "export.json", "sweep.nc")


def written_by_semisub(folder: Path) -> bool:
    """Empty, or carries :data:`MARKER` (or an output of a version before it)."""
    entries = [p.name for p in folder.iterdir()]
    return not entries or MARKER in entries or any(n in entries for n in _OUTPUTS)


@contextmanager
def atomic_directory(path: str | os.PathLike, command: str = "run") -> Iterator[Path]:
    """Build a directory in a hidden sibling, then swap it for ``path`` as a whole.

    The old folder (if any) is renamed aside, the new one renamed into place, and only then is
    the old one deleted: a reader sees the old set or the new set, never a mix, whatever the
    old folder contains (read-only entries included).  On failure or interrupt nothing under
    ``path`` changes; staging left by a killed run is removed by the next one.
    """
    dest = check_output_folder(path, command)
    dest.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_staging(dest)
    staging = Path(tempfile.mkdtemp(prefix=_prefix(dest), suffix=".part", dir=dest.parent))
    try:
        yield staging
        (staging / MARKER).write_text(f"written by semisub {command}; the next `semisub {command}` into it replaces "
                                      "this folder as a whole\n", encoding="utf-8")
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
        release_output(dest)


def _make_writable_and_retry(func, path, _exc) -> None:
    """rmtree's error handler: a read-only entry in the old output is made writable, then removed."""
    parent = os.path.dirname(path)
    try:
        os.chmod(parent, 0o700)
        os.chmod(path, 0o700)
        func(path)
    except OSError:
        pass  # left as a hidden .old entry; the next run removes it
