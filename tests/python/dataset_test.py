"""futureloc.data.torch.FutureDataset: every frame through a DataLoader with two workers, as documented."""
import json
import re

import numpy
import pytest
import torch
from torch.utils.data import DataLoader

import futureloc.data.torch as fdt
from futureloc.data import Corpus
from futureloc.data.torch import FutureDataset


def documented_table():
    """{key: (dtype, shape)} from the module's documented table."""
    table = {}
    for line in fdt.__doc__.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[1] not in ("dtype", "---"):
            for key in cells[0].split(","):
                table[key.strip()] = (cells[1], cells[2])
    return table


def shape_of(text, height, width, futures=0):
    text = text.replace("H", str(height)).replace("W", str(width)).replace("K", str(futures))
    return tuple(int(v) for v in re.findall(r"\d+", text))


def test_samples_have_the_documented_dtypes_and_shapes(tiny):
    info = json.loads((tiny / "corpus.json").read_text())
    height, width = info["config"]["height"], info["config"]["width"]
    table = documented_table()
    sample = FutureDataset(tiny)[0]
    assert set(sample) == set(table), "the table and the sample name the same keys"
    for key, (dtype, shape) in table.items():
        assert str(sample[key].dtype) == f"torch.{dtype}", key
        assert tuple(sample[key].shape) == shape_of(shape, height, width, info["config"]["futures_count"]), key


def test_a_dataloader_with_two_workers_yields_every_frame_once_with_its_values(tiny):
    dataset = FutureDataset(tiny)
    corpus = Corpus(tiny)
    seen = []
    for batch in DataLoader(dataset, batch_size=4, num_workers=2, shuffle=False):
        assert batch["egospace_exact"].shape[1:] == (32, 32)
        for row, index in enumerate(batch["index"].tolist()):
            frame = corpus[index]
            numpy.testing.assert_array_equal(batch["future_ego"][row].numpy(), frame.future_ego.astype(numpy.float32))
            numpy.testing.assert_array_equal(batch["left"][row].numpy(), frame.left.transpose(2, 0, 1))
            numpy.testing.assert_array_equal(batch["depth_exact"][row, 0].numpy(), frame.depth_exact)
            assert bool(batch["has_stereo_plane"][row]) == frame.has_stereo_plane
            seen.append(index)
    assert sorted(seen) == list(range(len(corpus)))


def test_a_null_stereo_plane_gives_no_information_and_says_so(null_stereo_corpus):
    sample = FutureDataset(null_stereo_corpus)[0]
    assert not bool(sample["has_stereo_plane"])
    assert torch.all(sample["egospace_stereo"] == fdt.NO_INFORMATION_M)
    batch = next(iter(DataLoader(FutureDataset(null_stereo_corpus), batch_size=3, num_workers=2)))
    assert batch["has_stereo_plane"].tolist()[0] is False


def test_fields_choose_what_is_read_and_unknown_ones_are_refused(tiny):
    sample = FutureDataset(tiny, fields=("egospace_stereo", "future_ego"))[1]
    assert set(sample) == {"egospace_stereo", "future_ego", "has_stereo_plane", "index"}
    with pytest.raises(ValueError, match="fields: unknown depth_stereo"):
        FutureDataset(tiny, fields=("depth_stereo",))


def test_plausible_futures_batch_padded_to_the_corpus_count(tiny):
    dataset = FutureDataset(tiny, fields=("future_ego", "plausible_ego", "plausible_weight", "plausible_class"))
    count = json.loads((tiny / "corpus.json").read_text())["config"]["futures_count"]
    corpus = Corpus(tiny)
    batch = next(iter(torch.utils.data.DataLoader(dataset, batch_size=len(dataset))))
    assert tuple(batch["plausible_ego"].shape) == (len(dataset), count, 30, 2)
    torch.testing.assert_close(batch["plausible_weight"].sum(dim=1), torch.ones(len(dataset)), atol=1e-4, rtol=0)
    for i, frame in enumerate(corpus):
        futures = frame.plausible_futures
        n = len(futures["weight"])
        assert (batch["plausible_class"][i, n:] == -1).all() and (batch["plausible_weight"][i, n:] == 0).all()
        assert (batch["plausible_class"][i, :n] >= 0).all()
        # The true future's row is the frame's future, to the millimetre it is stored at.
        true_row = batch["plausible_ego"][i, futures["true_index"]]
        torch.testing.assert_close(true_row, batch["future_ego"][i], atol=1e-3, rtol=0)
