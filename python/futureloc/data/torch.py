"""futureloc.data.torch: a corpus as a torch.utils.data.Dataset (python3-torch).

    from torch.utils.data import DataLoader
    from futureloc.data.torch import FutureDataset
    dataset = FutureDataset("demo/", split="train")
    for batch in DataLoader(dataset, batch_size=8, num_workers=2):
        batch["egospace_stereo"]   # (8, 32, 32) float32

One sample is a dict of tensors (H x W is the corpus's image size; shapes
without the batch axis):

| key | dtype | shape | content |
| --- | --- | --- | --- |
| left, right | uint8 | (3, H, W) | the rectified pair, RGB, channels first |
| depth | float32 | (1, H, W) | the corpus's stereo depth, metres, 0 = invalid |
| depth_exact | float32 | (1, H, W) | exact depth, metres, 0 = sky or beyond 65.5 m |
| egospace_exact | float32 | (32, 32) | EgoSpace map from exact depth in the true ego frame |
| egospace_stereo | float32 | (32, 32) | from stereo depth; 2.0 (no information) where has_stereo_plane is False |
| has_stereo_plane | bool | () | False where RANSAC found no plane on the stereo depth (the record's null fields) |
| labels_egospace | uint8 | (32, 32) | ground labels at the EgoSpace samples (0 outside view, 1 visible, 2 occluded, 3 occupied, 4 no ground) |
| labels_ground | uint8 | (100, 100) | ground labels on the 0.2 m raster of the ego frame |
| future_ego | float32 | (30, 2) | the next 15 s at 2 Hz, ego frame (x left, z ahead), metres |
| future_camera | float32 | (30, 3) | the same points, camera frame |
| K | float32 | (3, 3) | left camera intrinsics |
| world_from_camera | float32 | (4, 4) | the left camera's pose |
| gaze_pitch_deg | float32 | () | true head pitch, > 0 looks down |
| plausible_ego | float32 | (K, 30, 2) | the frame's plausible futures in the ego frame, K = the corpus's futures_count, zero rows as padding |
| plausible_weight | float32 | (K,) | their weights, summing to 1; 0 for padding |
| plausible_class | int64 | (K,) | their homotopy classes (0: the true future's); -1 for padding |
| index | int64 | () | the sample's index in the dataset |

In features mode (no images) left, right, depth and depth_exact are left out; in a corpus generated
without plausible futures (futures_count 0, or before they existed), the three plausible_ fields are.
`fields=` keeps only the keys named (and has_stereo_plane, index), which reads
fewer files: fields=("egospace_stereo", "future_ego") reads two small files a frame.
"""
from __future__ import annotations

from typing import Optional, Sequence

import numpy
import torch
from torch.utils.data import Dataset

from .corpus import Corpus

IMAGE_FIELDS = ("left", "right", "depth", "depth_exact")
PLAUSIBLE_FIELDS = ("plausible_ego", "plausible_weight", "plausible_class")
ALL_FIELDS = IMAGE_FIELDS + ("egospace_exact", "egospace_stereo", "labels_egospace", "labels_ground", "future_ego",
                             "future_camera", "K", "world_from_camera", "gaze_pitch_deg") + PLAUSIBLE_FIELDS
NO_INFORMATION_M = 2.0  # phi_max: what an EgoSpace sample holds where nothing is known


class FutureDataset(Dataset):
    """The frames of a corpus (or of one split of it) as dicts of tensors; see the module's table."""

    def __init__(self, corpus, split: Optional[str] = None, split_file=None, fields: Optional[Sequence[str]] = None,
                 transform=None):
        self.corpus = corpus if isinstance(corpus, Corpus) else Corpus(corpus, split=split, split_file=split_file)
        config = self.corpus.info.get("config", {})
        has_images = config.get("mode", "full") == "full"
        # Padded to the corpus's count, so that samples batch.
        self.futures_count = int(config.get("futures_count", 0))
        wanted = tuple(fields) if fields is not None else ALL_FIELDS
        unknown = [f for f in wanted if f not in ALL_FIELDS]
        if unknown:
            raise ValueError(f"fields: unknown {', '.join(unknown)} (known: {', '.join(ALL_FIELDS)})")
        if not has_images and fields is not None and any(f in IMAGE_FIELDS for f in wanted):
            raise ValueError(f"fields: {self.corpus.root} is a features-mode corpus; it has no images")
        if self.futures_count == 0 and fields is not None and any(f in PLAUSIBLE_FIELDS for f in wanted):
            raise ValueError(f"fields: {self.corpus.root} was generated without plausible futures (futures_count 0)")
        self.fields = tuple(f for f in wanted if (has_images or f not in IMAGE_FIELDS) and
                            (self.futures_count > 0 or f not in PLAUSIBLE_FIELDS))
        self.transform = transform

    def __len__(self) -> int:
        return len(self.corpus)

    def __getitem__(self, index: int) -> dict:
        frame = self.corpus[index]
        sample = {"has_stereo_plane": torch.tensor(frame.has_stereo_plane), "index": torch.tensor(index)}
        futures = frame.plausible_futures if any(f in PLAUSIBLE_FIELDS for f in self.fields) else None
        for name in self.fields:
            if name in ("left", "right"):
                image = getattr(frame, name)
                sample[name] = torch.from_numpy(numpy.ascontiguousarray(image.transpose(2, 0, 1)))
            elif name in ("depth", "depth_exact"):
                sample[name] = torch.from_numpy(getattr(frame, name)[None])
            elif name == "egospace_stereo":
                phi = frame.egospace_stereo
                if phi is None:
                    phi = numpy.full_like(frame.egospace_exact, NO_INFORMATION_M)
                sample[name] = torch.from_numpy(phi)
            elif name in PLAUSIBLE_FIELDS:
                sample[name] = self._plausible(frame.key, futures, len(frame.record["future_ego"]), name)
            elif name == "gaze_pitch_deg":
                sample[name] = torch.tensor(frame.gaze_pitch_deg, dtype=torch.float32)
            else:
                value = getattr(frame, name)
                if value.dtype == numpy.float64:
                    value = value.astype(numpy.float32)
                sample[name] = torch.from_numpy(numpy.ascontiguousarray(value))
        return self.transform(sample) if self.transform is not None else sample

    def _plausible(self, key: str, futures: Optional[dict], points: int, name: str) -> torch.Tensor:
        count = 0 if futures is None else len(futures["weight"])
        if count > self.futures_count:
            raise ValueError(f"{key}: {count} plausible futures, more than the corpus's futures_count "
                             f"{self.futures_count}")
        if name == "plausible_ego":
            value = numpy.zeros((self.futures_count, points, 2), dtype=numpy.float32)
            if count:
                value[:count] = futures["ego"]
        elif name == "plausible_weight":
            value = numpy.zeros(self.futures_count, dtype=numpy.float32)
            if count:
                value[:count] = futures["weight"]
        else:
            value = numpy.full(self.futures_count, -1, dtype=numpy.int64)
            if count:
                value[:count] = futures["route_class"]
        return torch.from_numpy(value)
