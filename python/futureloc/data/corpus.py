"""A futureloc corpus (docs/dataset.md) read with numpy: units, frames, split files, lazy loading.

    from futureloc.data import Corpus
    corpus = Corpus("demo/")                         # every indexed frame
    train = Corpus("demo/", split="train")           # the units of DIR/split.json's "train"
    frame = train[0]
    frame.left, frame.depth_exact, frame.future_ego  # read when first used

Only the records' byte offsets are held in memory: a record is parsed, and its
files read, when a frame is asked for, so that a corpus of 55,000 frames opens
at once and a DataLoader worker receives only the offsets when it is forked.
"""
from __future__ import annotations

import io
import json
import os
import re
from dataclasses import dataclass
from typing import Iterator, List, Optional, Sequence

import numpy

from .. import _native

_UNIT = re.compile(rb'"unit"\s*:\s*"([^"]*)"')


class CorpusError(ValueError):
    """A corpus that cannot be read: the message names the file and the problem."""


def _read_split(split_file: str, split: str) -> dict:
    try:
        with open(split_file, encoding="utf-8") as f:
            document = json.load(f)
    except OSError as e:
        raise CorpusError(f"{split_file}: cannot read it ({e.strerror})") from None
    except json.JSONDecodeError as e:
        raise CorpusError(f"{split_file}: not JSON ({e.msg}, line {e.lineno})") from None
    if not isinstance(document, dict):
        raise CorpusError(f"{split_file}: expected an object with train, validation and test")
    if split not in document or not isinstance(document[split], dict):
        known = ", ".join(k for k, v in document.items() if isinstance(v, dict))
        raise CorpusError(f"{split_file}: no split '{split}' (it has {known or 'none'})")
    return document[split]


@dataclass
class Frame:
    """One corpus frame: its record (docs/dataset.md's table), and its files read when first used.

    A frame whose stereo plane was not found has `has_stereo_plane` False and
    `egospace_stereo` None; in features mode the image attributes are None."""
    root: str
    record: dict

    # ---- where it is ----
    @property
    def key(self) -> str:
        """<unit>/<NNNNNN>: unique in the corpus, and the WebDataset key of the frame."""
        return f"{self.record['unit']}/{self.record['number']:06d}"

    @property
    def unit(self) -> str:
        return self.record["unit"]

    @property
    def number(self) -> int:
        return self.record["number"]

    @property
    def scene(self) -> str:
        """<family>-sSS, the scene's file name without .glb."""
        return os.path.splitext(os.path.basename(self.record["scene"]["file"]))[0]

    # ---- geometry ----
    @property
    def K(self) -> numpy.ndarray:
        i = self.record["intrinsics"]
        return numpy.array([[i["fx"], 0.0, i["cx"]], [0.0, i["fy"], i["cy"]], [0.0, 0.0, 1.0]])

    @property
    def intrinsics(self) -> dict:
        return self.record["intrinsics"]

    @property
    def world_from_camera(self) -> numpy.ndarray:
        return numpy.asarray(self.record["world_from_camera"], dtype=numpy.float64).reshape(4, 4)

    @property
    def future_ego(self) -> numpy.ndarray:
        """(30, 2) float64: the next 15 s of feet positions at 2 Hz, ego frame (x left, z ahead)."""
        return numpy.asarray(self.record["future_ego"], dtype=numpy.float64).reshape(-1, 2)

    @property
    def future_camera(self) -> numpy.ndarray:
        return numpy.asarray(self.record["future_camera"], dtype=numpy.float64).reshape(-1, 3)

    @property
    def future_world(self) -> numpy.ndarray:
        return numpy.asarray(self.record["future_world"], dtype=numpy.float64).reshape(-1, 3)

    @property
    def plausible_futures(self) -> Optional[dict]:
        """Every future the wearer could have walked from this frame (docs/dataset.md, "Plausible futures"),
        or None for a corpus generated without them: "ego" (N, 30, 2), "camera" and "world" (N, 30, 3)
        float64, "weight" (N,) summing to 1, "route_class" (N,) int64 homotopy classes (0: the true future's),
        "destination" (N kinds), and "true_index", the true future's row."""
        value = self.record.get("plausible_futures")
        if value is None:
            return None
        futures = value["futures"]
        return {
            "ego": numpy.asarray([f["ego"] for f in futures], dtype=numpy.float64).reshape(len(futures), -1, 2),
            "camera": numpy.asarray([f["camera"] for f in futures], dtype=numpy.float64).reshape(len(futures), -1, 3),
            "world": numpy.asarray([f["world"] for f in futures], dtype=numpy.float64).reshape(len(futures), -1, 3),
            "weight": numpy.asarray([f["weight"] for f in futures], dtype=numpy.float64),
            "route_class": numpy.asarray([f["class"] for f in futures], dtype=numpy.int64),
            "destination": [f["destination"] for f in futures],
            "true_index": int(value["true_index"]),
        }

    @property
    def people(self) -> Optional[dict]:
        """The crowd at this frame (docs/dataset.md, "The crowd"), or None for a record without it: "id" (P,)
        int64 (labels_instance 32768 + id), "height_m" (P,), "position_world", "velocity_world",
        "position_camera", "velocity_camera" (P, 3), "position_ego", "velocity_ego" (P, 2), "future_world",
        "future_camera" (P, 30, 3), "future_ego" (P, 30, 2) float64, "visible_pixels" (P,) int64, and "bbox"
        (P, 4) float64 (u_min, v_min, u_max, v_max; NaN for people not in view)."""
        value = self.record.get("people")
        if value is None:
            return None
        count = len(value)
        out = {"id": numpy.asarray([p["id"] for p in value], dtype=numpy.int64).reshape(count),
               "height_m": numpy.asarray([p["height_m"] for p in value], dtype=numpy.float64).reshape(count),
               "visible_pixels": numpy.asarray([p["visible_pixels"] for p in value], dtype=numpy.int64).reshape(count),
               "bbox": numpy.asarray([p.get("bbox", [numpy.nan] * 4) for p in value],
                                     dtype=numpy.float64).reshape(count, 4)}
        for key, width in (("position_world", 3), ("velocity_world", 3), ("position_camera", 3),
                           ("velocity_camera", 3), ("position_ego", 2), ("velocity_ego", 2)):
            out[key] = numpy.asarray([p[key] for p in value], dtype=numpy.float64).reshape(count, width)
        points = len(self.record["future_world"])  # every future has the wearer's number of points
        for key, width in (("future_world", 3), ("future_camera", 3), ("future_ego", 2)):
            out[key] = numpy.asarray([p[key] for p in value], dtype=numpy.float64).reshape(count, points, width)
        return out

    @property
    def gaze_pitch_deg(self) -> float:
        return float(self.record["gaze_pitch_deg"])

    @property
    def has_stereo_plane(self) -> bool:
        return self.record.get("ground_plane_stereo") is not None

    # ---- files ----
    def _bytes(self, key: str) -> Optional[bytes]:
        """The content of the file the record names under `key`, None when it names none."""
        relative = self.record.get(key)
        if relative is None:
            return None
        path = os.path.join(self.root, relative)
        try:
            with open(path, "rb") as f:
                return f.read()
        except OSError as e:
            raise CorpusError(f"{path}: cannot read it ({e.strerror}); the frame {self.key} names it") from None

    def _png(self, key: str) -> Optional[numpy.ndarray]:
        data = self._bytes(key)
        return None if data is None else _native.decode_png(data, self.record[key])

    def _npy(self, key: str) -> Optional[numpy.ndarray]:
        data = self._bytes(key)
        return None if data is None else numpy.load(io.BytesIO(data), allow_pickle=False)

    @property
    def left(self) -> Optional[numpy.ndarray]:
        """uint8 (H, W, 3) RGB, or None (features mode)."""
        return self._png("left")

    @property
    def right(self) -> Optional[numpy.ndarray]:
        return self._png("right")

    def _depth_m(self, key: str) -> Optional[numpy.ndarray]:
        stored = self._png(key)
        if stored is None:
            return None
        # As `futureloc predict --depth` reads the same PNG: the stored value times the scale in double, then float32.
        metres = (stored.astype(numpy.float64) * float(self.record.get("depth_scale", 0.001))).astype(numpy.float32)
        metres[stored == 0] = 0.0
        return metres

    @property
    def depth(self) -> Optional[numpy.ndarray]:
        """float32 (H, W) metres from the corpus's stereo matcher, 0 = invalid; or None."""
        return self._depth_m("depth")

    @property
    def depth_exact(self) -> Optional[numpy.ndarray]:
        """float32 (H, W) metres, exact, 0 = sky or beyond 65.5 m; or None."""
        return self._depth_m("depth_exact")

    @property
    def egospace_exact(self) -> numpy.ndarray:
        return self._npy("egospace_exact")

    @property
    def egospace_stereo(self) -> Optional[numpy.ndarray]:
        """float32 (32, 32), or None where no stereo plane was found."""
        return self._npy("egospace_stereo")

    @property
    def labels_egospace(self) -> numpy.ndarray:
        return self._npy("labels_egospace")

    @property
    def labels_ground(self) -> numpy.ndarray:
        return self._npy("labels_ground")

    def load(self) -> dict:
        """Every array of the frame in one dict, None for what the frame lacks (null stereo fields,
        images in features mode), with `has_stereo_plane` saying which case it is."""
        return {
            "key": self.key, "unit": self.unit, "number": self.number, "scene": self.scene,
            "left": self.left, "right": self.right, "depth": self.depth, "depth_exact": self.depth_exact,
            "egospace_exact": self.egospace_exact, "egospace_stereo": self.egospace_stereo,
            "labels_egospace": self.labels_egospace, "labels_ground": self.labels_ground,
            "future_ego": self.future_ego, "future_camera": self.future_camera, "future_world": self.future_world,
            "K": self.K, "world_from_camera": self.world_from_camera, "gaze_pitch_deg": self.gaze_pitch_deg,
            "has_stereo_plane": self.has_stereo_plane, "plausible_futures": self.plausible_futures,
            "people": self.people, "record": self.record,
        }


class Corpus(Sequence[Frame]):
    """The frames of a corpus directory, in unit order, optionally one split of a split file.

    split: "train", "validation" or "test" of `split_file` (default DIR/split.json), whose shape is
    {"train": {"units": [...], "scenes": [...]}, ...} (extra keys are ignored). A frame belongs to
    the split when its unit is listed, or, for a split that lists no units, when its scene is.
    units: keep only these units (names as in corpus.json)."""

    def __init__(self, path, split: Optional[str] = None, split_file=None, units: Optional[Sequence[str]] = None):
        self.root = os.fspath(path)
        corpus_json = os.path.join(self.root, "corpus.json")
        try:
            with open(corpus_json, encoding="utf-8") as f:
                self.info = json.load(f)
        except OSError as e:
            raise CorpusError(f"{corpus_json}: cannot read it ({e.strerror}); is {self.root} a corpus?") from None
        except json.JSONDecodeError as e:
            raise CorpusError(f"{corpus_json}: not JSON ({e.msg})") from None
        if self.info.get("format") != "futureloc-corpus":
            raise CorpusError(f"{corpus_json}: not a futureloc corpus description")
        self.split = split
        keep_units: Optional[set] = set(units) if units is not None else None
        keep_scenes: Optional[set] = None
        if split is not None:
            split_file = os.fspath(split_file) if split_file is not None else os.path.join(self.root, "split.json")
            chosen = _read_split(split_file, split)
            if chosen.get("units"):
                listed = set(chosen["units"])
                keep_units = listed if keep_units is None else keep_units & listed
            elif chosen.get("scenes"):
                keep_scenes = set(chosen["scenes"])
            else:
                raise CorpusError(f"{split_file}: split '{split}' lists neither units nor scenes")
        # (manifest file, offset, length) of each kept record.
        self._lines: List[tuple] = []
        manifests = self._manifests()
        for manifest in manifests:
            with open(manifest, "rb") as f:
                data = f.read()
            offset = 0
            for line in data.split(b"\n"):
                if line.strip():
                    match = _UNIT.search(line)
                    unit = match.group(1).decode() if match else json.loads(line).get("unit")
                    if keep_units is None or unit in keep_units:
                        self._lines.append((manifest, offset, len(line), unit))
                offset += len(line) + 1
        if keep_scenes is not None:
            self._lines = [entry for entry in self._lines if self._scene_of(entry) in keep_scenes]
        self.units: List[str] = list(dict.fromkeys(entry[3] for entry in self._lines))

    def _manifests(self) -> List[str]:
        index = os.path.join(self.root, "manifest.jsonl")
        if os.path.isfile(index):
            return [index]
        # Not indexed yet (`futureloc corpus index`): every complete unit's own manifest.
        found = [os.path.join(self.root, "episodes", u, "manifest.jsonl") for u in self.info.get("units", [])]
        found = [m for m in found if os.path.isfile(m)]
        if not found:
            raise CorpusError(f"{index}: missing, and no unit has a manifest.jsonl (is the corpus generated?)")
        return found

    def _record(self, entry: tuple) -> dict:
        manifest, offset, length, _ = entry
        with open(manifest, "rb") as f:
            f.seek(offset)
            line = f.read(length)
        try:
            return json.loads(line)
        except json.JSONDecodeError as e:
            raise CorpusError(f"{manifest}: a record at byte {offset} is not JSON ({e.msg})") from None

    def _scene_of(self, entry: tuple) -> str:
        return Frame(self.root, self._record(entry)).scene

    def __len__(self) -> int:
        return len(self._lines)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        if index < 0:
            index += len(self)
        if not 0 <= index < len(self):
            raise IndexError(f"frame {index} of a corpus of {len(self)}")
        return Frame(self.root, self._record(self._lines[index]))

    def __iter__(self) -> Iterator[Frame]:
        for i in range(len(self)):
            yield self[i]

    def frames_of(self, unit: str) -> List[Frame]:
        return [Frame(self.root, self._record(e)) for e in self._lines if e[3] == unit]

    def __repr__(self) -> str:
        split = f", split={self.split!r}" if self.split else ""
        return f"Corpus({self.root!r}{split}: {len(self.units)} units, {len(self)} frames)"
