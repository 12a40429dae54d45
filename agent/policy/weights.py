"""A checkpoint's weights and metadata without torch: the ``.npz`` export, its checks, its loader.

``freeway train`` writes ``model.pt`` (torch, :mod:`agent.policy.checkpoint`) and, beside it,
``model.npz``: the same state dict as float32 arrays under the same keys, the same metadata as
JSON (``__meta__``) and where it came from (``__export__``: the ``.pt`` file's name and sha256).
The checksum in the metadata is :func:`weights_checksum` over the arrays in key order, the same
bytes torch's tensors hold, so :func:`read_npz` verifies that an export holds exactly the
checkpoint's weights, byte for byte. The service loads exports with numpy alone.

:func:`load_weights` takes either file: a ``.pt`` is read through its export when the export is
there and was made from this very file (its sha256 matches), else through torch (imported only
then); a ``.pt`` that is gone but whose export is there is read from the export.
"""

import hashlib
import io
import json
import logging
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from agent.contract import ACTION_NAMES, GridSpec
from agent.policy.encoding import ENCODINGS
from agent.policy.forward import as_arrays

FORMAT = "freeway-ddqn/1"
EXPORT_SUFFIX = ".npz"
META_KEY, EXPORT_KEY = "__meta__", "__export__"
#: Zip entries get this date, so that the same weights always give the same file.
_ZIP_DATE = (1980, 1, 1, 0, 0, 0)

log = logging.getLogger("agent.policy")


class CheckpointError(ValueError):
    """A checkpoint that is missing, corrupt or made for another grid or action set."""


def weights_checksum(arrays: Mapping[str, np.ndarray]) -> str:
    """sha256 over the weights in key order (each key, then its array's bytes): identifies a
    model independently of its metadata; the same for a torch state dict and its export."""
    h = hashlib.sha256()
    for key in sorted(arrays):
        h.update(key.encode())
        h.update(np.ascontiguousarray(arrays[key]).tobytes())
    return h.hexdigest()


def file_sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def export_path(checkpoint: str | Path) -> Path:
    """Where a checkpoint's export lives: beside it, ``model.pt`` -> ``model.npz``."""
    return Path(checkpoint).with_suffix(EXPORT_SUFFIX)


def check_meta(path: Path, meta: Any) -> str:
    """Refuse metadata of another format, grid or action set; the input encoding it records."""
    if not isinstance(meta, dict):
        raise CheckpointError(f"checkpoint {path} is not a freeway-ddqn checkpoint")
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"checkpoint {path} has format {meta.get('format')!r}, not {FORMAT}")
    grid = meta.get("grid")
    if isinstance(grid, dict) and "stopped_value" not in grid:
        # trained before stopped cars painted GridSpec.stopped_value: where they stood the net
        # saw 0.0 instead of 0.01, a difference it cannot tell (docs/decisions.md)
        grid = {**grid, "stopped_value": GridSpec().stopped_value}
    if grid != GridSpec().as_dict():
        raise CheckpointError(
            f"checkpoint {path} was trained on grid {meta.get('grid')}, not {GridSpec().as_dict()}"
        )
    if list(meta.get("actions", [])) != list(ACTION_NAMES):
        raise CheckpointError(
            f"checkpoint {path} has actions {meta.get('actions')}, not {list(ACTION_NAMES)}"
        )
    encoding = meta.get("input_encoding", "scaled")  # older checkpoints are all "scaled"
    if encoding not in ENCODINGS:
        raise CheckpointError(f"checkpoint {path} has an unknown input encoding {encoding!r}")
    return encoding


def check_checksum(path: Path, arrays: Mapping[str, np.ndarray], meta: dict) -> None:
    if weights_checksum(arrays) != meta.get("checksum"):
        raise CheckpointError(
            f"checkpoint {path} is corrupt: its weights do not match its checksum"
        )


@dataclass(frozen=True)
class Weights:
    """A checked checkpoint: its arrays (the state dict's keys), metadata and input encoding."""

    arrays: dict[str, np.ndarray]
    meta: dict[str, Any]
    encoding: str
    #: The file the arrays were read from (a ``.npz``, or the ``.pt`` through torch).
    read_from: Path


def write_npz(
    path: Path, arrays: Mapping[str, np.ndarray], meta: dict[str, Any], source: Path | None = None
) -> Path:
    """The export: each array as ``KEY.npy`` (float32, little-endian), ``__meta__`` and
    ``__export__`` as UTF-8 JSON bytes; a zip without dates or compression (the same weights
    give the same bytes). Written to a temporary name, then renamed."""
    export = {"source": source.name, "source_sha256": file_sha256(source)} if source else {}
    entries = {k: np.ascontiguousarray(v, dtype="<f4") for k, v in sorted(arrays.items())}
    for key, document in ((META_KEY, meta), (EXPORT_KEY, export)):
        entries[key] = np.frombuffer(json.dumps(document).encode(), np.uint8)
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.name + ".partial")
    with zipfile.ZipFile(partial, "w", compression=zipfile.ZIP_STORED) as archive:
        for key, array in entries.items():
            buffer = io.BytesIO()
            np.lib.format.write_array(buffer, array, allow_pickle=False)
            archive.writestr(zipfile.ZipInfo(f"{key}.npy", date_time=_ZIP_DATE), buffer.getvalue())
    partial.replace(path)
    return path


def read_npz(path: str | Path) -> tuple[Weights, dict[str, Any]]:
    """An export, checked as a checkpoint is (format, grid, actions, encoding) and against its
    checksum; also its ``__export__`` record (the source file's name and sha256)."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist")
    try:
        with np.load(path, allow_pickle=False) as npz:
            entries = {key: npz[key] for key in npz.files}
        meta = json.loads(bytes(entries.pop(META_KEY)).decode())
        export = json.loads(bytes(entries.pop(EXPORT_KEY, np.zeros(0, np.uint8))) or b"{}")
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, UnicodeDecodeError) as exc:
        raise CheckpointError(f"checkpoint {path} is not a readable export: {exc}") from None
    encoding = check_meta(path, meta)
    if any(a.dtype != np.float32 for a in entries.values()):
        raise CheckpointError(f"checkpoint {path} holds arrays that are not float32")
    check_checksum(path, entries, meta)
    return Weights(entries, meta, encoding, path), export


def fresh_export(checkpoint: Path) -> Path | None:
    """The export beside ``checkpoint`` if it was made from this very file, else None."""
    export = export_path(checkpoint)
    if not export.is_file():
        return None
    try:
        with np.load(export, allow_pickle=False) as npz:
            record = json.loads(bytes(npz[EXPORT_KEY]).decode()) if EXPORT_KEY in npz else {}
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, UnicodeDecodeError):
        return None
    if not checkpoint.is_file():
        return export
    return export if record.get("source_sha256") == file_sha256(checkpoint) else None


def read_checkpoint(path: str | Path) -> Weights:
    """A ``.pt`` through torch (imported only here), refusing any whose grid, actions or
    checksum do not match. Here, not beside the torch writer, as :func:`load_weights` needs it."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist")
    try:
        import torch
    except ImportError as exc:  # a serving install without torch
        raise CheckpointError(
            f"checkpoint {path} has no up-to-date export {export_path(path).name} beside it, and "
            f"reading the .pt needs torch ({exc}); run `freeway export {path}` where torch is"
        ) from None
    try:
        blob = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many types for a corrupt or foreign file
        raise CheckpointError(f"checkpoint {path} is not a readable torch file: {exc}") from None
    if not isinstance(blob, dict) or "state_dict" not in blob or "meta" not in blob:
        raise CheckpointError(f"checkpoint {path} is not a freeway-ddqn checkpoint")
    meta, state = blob["meta"], blob["state_dict"]
    encoding = check_meta(path, meta)
    if not isinstance(state, dict) or not all(isinstance(v, torch.Tensor) for v in state.values()):
        raise CheckpointError(f"checkpoint {path} is not a freeway-ddqn checkpoint")
    arrays = as_arrays({k: v.contiguous() for k, v in state.items()})
    check_checksum(path, arrays, meta)
    return Weights(arrays, meta, encoding, path)


def load_weights(path: str | Path) -> Weights:
    """A checkpoint (``.pt``) or its export (``.npz``), checked; torch only where no fresh
    export of a ``.pt`` is there (see the module)."""
    path = Path(path)
    if path.suffix == EXPORT_SUFFIX:
        return read_npz(path)[0]
    export = fresh_export(path)
    if export is not None:
        return read_npz(export)[0]
    if export_path(path).is_file() and path.is_file():
        log.warning("%s is older than %s: reading the .pt through torch", export_path(path), path)
    return read_checkpoint(path)
