"""futureloc.data.Corpus on the tiny corpus: every frame, split files, null stereo fields, lazy reading."""
import json
import os
import pathlib
import re
import shutil

import numpy
import pytest

from futureloc.data import Corpus, CorpusError

SOURCE = pathlib.Path(os.environ.get("FUTURELOC_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def records(root):
    return [json.loads(line) for line in (pathlib.Path(root) / "manifest.jsonl").read_text().splitlines() if line]


def test_every_indexed_frame_in_order_with_its_arrays(tiny):
    corpus = Corpus(tiny)
    expected = records(tiny)
    info = json.loads((tiny / "corpus.json").read_text())
    height, width = info["config"]["height"], info["config"]["width"]
    assert len(corpus) == len(expected)
    assert corpus.units == list(dict.fromkeys(r["unit"] for r in expected))
    assert [f.record for f in corpus] == expected
    frame = corpus[len(corpus) // 2]
    assert frame.left.shape == (height, width, 3) and frame.left.dtype == numpy.uint8
    assert frame.depth_exact.shape == (height, width) and frame.depth_exact.dtype == numpy.float32
    assert frame.egospace_exact.shape == (32, 32) and frame.labels_ground.shape == (100, 100)
    assert frame.future_ego.shape == (30, 2)
    assert frame.K[0, 0] == frame.record["intrinsics"]["fx"] and frame.K[1, 2] == frame.record["intrinsics"]["cy"]
    assert frame.key == f"{frame.unit}/{frame.number:06d}"
    numpy.testing.assert_array_equal(corpus[-1].record["frame"], expected[-1]["frame"])


def test_stereo_fields_that_are_null_are_tolerated_and_said(null_stereo_corpus, tiny):
    corpus = Corpus(null_stereo_corpus)
    first = corpus[0]
    assert not first.has_stereo_plane and first.egospace_stereo is None
    sample = first.load()
    assert sample["has_stereo_plane"] is False and sample["egospace_stereo"] is None
    assert sample["egospace_exact"].shape == (32, 32)  # the rest of the frame is there
    # And the real corpus agrees with its records wherever RANSAC found no plane.
    for frame in Corpus(tiny):
        assert frame.has_stereo_plane == (frame.record["ground_plane_stereo"] is not None)
        assert (frame.egospace_stereo is None) == (frame.record["egospace_stereo"] is None)


def test_a_split_file_picks_units_or_scenes_and_ignores_extra_keys(tiny, tmp_path):
    corpus = Corpus(tiny)
    units = corpus.units
    scene_of_last = corpus.frames_of(units[-1])[0].scene
    split = {"train": {"units": units[:2], "scenes": ["ignored when units are given"], "note": "extra"},
             "validation": {"scenes": [scene_of_last]},
             "test": {"units": units[2:]},
             "seed": 7}
    split_file = tmp_path / "split.json"
    split_file.write_text(json.dumps(split))
    train = Corpus(tiny, split="train", split_file=split_file)
    assert train.units == units[:2]
    assert len(train) == sum(1 for r in records(tiny) if r["unit"] in units[:2])
    validation = Corpus(tiny, split="validation", split_file=split_file)
    assert {f.scene for f in validation} == {scene_of_last} and len(validation) > 0
    test = Corpus(tiny, split="test", split_file=split_file)
    assert len(train) + len(test) == len(corpus)
    with pytest.raises(CorpusError, match=re.escape(f"{split_file}: no split 'training'")):
        Corpus(tiny, split="training", split_file=split_file)
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    with pytest.raises(CorpusError, match="broken.json: not JSON"):
        Corpus(tiny, split="train", split_file=broken)


def test_an_unindexed_corpus_reads_the_units_manifests(tiny, tmp_path):
    copy = tmp_path / "unindexed"
    copy.mkdir()
    shutil.copy(tiny / "corpus.json", copy)
    (copy / "episodes").symlink_to(tiny / "episodes")
    assert [f.record for f in Corpus(copy)] == records(tiny)


def test_files_are_read_when_used_and_a_missing_one_is_named(tiny, tmp_path):
    copy = tmp_path / "lazy"
    shutil.copytree(tiny, copy, symlinks=True)
    corpus = Corpus(copy)
    frame = corpus[3]
    missing = copy / frame.record["left"]
    missing.unlink()  # after opening: the corpus holds offsets, not files
    assert frame.future_ego.shape == (30, 2)
    with pytest.raises(CorpusError, match=re.escape(str(missing))):
        frame.left


def test_a_directory_that_is_no_corpus_is_named(tmp_path):
    with pytest.raises(CorpusError, match=re.escape(str(tmp_path / "corpus.json"))):
        Corpus(tmp_path)


def test_the_dataset_docs_snippets_run_on_every_frame(tiny, null_stereo_corpus):
    """docs/dataset.md's "Reading it" code blocks, on the tiny corpus and on one with a null stereo plane."""
    text = (SOURCE / "docs" / "dataset.md").read_text()
    section = text[text.index("## Reading it"):]
    section = section[:section.index("\n## ", 4)]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) >= 2, "docs/dataset.md: expected the snippet without futureloc and with futureloc.data"
    for root in (tiny, null_stereo_corpus):
        for block in blocks:
            code = re.sub(r'^root = ".*"$', f'root = "{root}/"', block, flags=re.M)
            assert code != block, "the snippet sets root = \"...\" on a line of its own"
            namespace = {}
            exec(compile(code, "docs/dataset.md", "exec"), namespace)
            assert namespace["count"] == len(records(root))


def test_the_crowd_reads_as_arrays_in_the_records_frames(tiny):
    seen = 0
    for frame in Corpus(tiny):
        people = frame.people
        assert people is not None, frame.key
        count = frame.record["crowd"]
        assert people["id"].shape == (count,) and people["future_world"].shape == (count, 30, 3)
        assert people["future_ego"].shape == (count, 30, 2) and people["bbox"].shape == (count, 4)
        # The camera-frame points are the world points seen from the frame's camera.
        camera_from_world = numpy.linalg.inv(frame.world_from_camera)
        world = people["position_world"]
        camera = world @ camera_from_world[:3, :3].T + camera_from_world[:3, 3]
        numpy.testing.assert_allclose(camera, people["position_camera"], atol=2e-3)
        visible = people["visible_pixels"] > 0
        assert numpy.all(numpy.isfinite(people["bbox"][visible])) and numpy.all(numpy.isnan(people["bbox"][~visible]))
        assert numpy.all(people["bbox"][visible, 0] <= people["bbox"][visible, 2])
        seen += int(visible.sum())
    assert seen > 0, "nobody is in view in the tiny corpus"


def test_plausible_futures_read_as_arrays_with_the_true_future_among_them(tiny):
    for frame in Corpus(tiny):
        futures = frame.plausible_futures
        assert futures is not None, frame.key
        n = len(futures["weight"])
        assert futures["ego"].shape == (n, 30, 2) and futures["world"].shape == (n, 30, 3)
        assert futures["camera"].shape == (n, 30, 3) and futures["route_class"].shape == (n,)
        assert abs(futures["weight"].sum() - 1.0) < 1e-4
        assert futures["destination"][futures["true_index"]] == "true"
        numpy.testing.assert_allclose(futures["ego"][futures["true_index"]], frame.future_ego, atol=1e-3)
        numpy.testing.assert_allclose(futures["world"][futures["true_index"]], frame.future_world, atol=1e-3)
