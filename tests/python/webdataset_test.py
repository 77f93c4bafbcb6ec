"""`futureloc corpus export --format webdataset`: tar shards that read back sample for sample as the directory."""
import json
import subprocess
import tarfile

import numpy
import pytest

from futureloc.data import Corpus, WebDatasetCorpus
from futureloc.data.webdataset import MEMBERS, split_member_name

from conftest import binary, run


def assert_same_sample(a: dict, b: dict, key: str):
    assert set(a) == set(b), key
    for name, value in a.items():
        if isinstance(value, numpy.ndarray):
            # NaN marks what is absent (the boxes of people out of view): equal where both are NaN.
            assert value.dtype == b[name].dtype and numpy.array_equal(
                value, b[name], equal_nan=value.dtype.kind == "f"), f"{key} {name}"
        elif isinstance(value, dict) and name != "record":  # the plausible futures and the crowd: arrays by name
            assert_same_sample(value, b[name], f"{key} {name}")
        else:
            assert value == b[name], f"{key} {name}"


@pytest.fixture(scope="module")
def exported(tiny, tmp_path_factory):
    out = tmp_path_factory.mktemp("wds") / "tiny-wds"
    summary = json.loads(run("-q", "corpus", "export", tiny, "--format", "webdataset", "-o", out,
                             "--frames-per-shard", 10).stdout)
    return out, summary


def test_shards_read_back_sample_for_sample(tiny, exported):
    out, summary = exported
    corpus = Corpus(tiny)
    frames = list(WebDatasetCorpus(out))
    assert summary["frames"] == len(corpus) == len(frames)
    assert summary["shards"] == -(-len(corpus) // 10)
    for directory_frame, tar_frame in zip(corpus, frames):
        assert tar_frame.key == directory_frame.key
        assert_same_sample(directory_frame.load(), tar_frame.load(), directory_frame.key)


def test_members_are_one_key_per_frame_with_the_documented_suffixes(exported):
    out, _ = exported
    index = json.loads((out / "index.json").read_text())
    with tarfile.open(out / index["shards"][0]["file"]) as tar:
        names = tar.getnames()
    keys = {}
    for name in names:
        key, suffix = split_member_name(name)
        keys.setdefault(key, []).append(suffix)
    assert len(keys) == index["shards"][0]["frames"]
    for key, suffixes in keys.items():
        assert suffixes[0] == "json" and set(suffixes) <= {"json", *MEMBERS.values()}, key
        assert {"left.png", "depth.png", "egospace_exact.npy"} <= set(suffixes), key


def test_the_same_corpus_gives_the_same_bytes(tiny, exported, tmp_path):
    out, _ = exported
    again = tmp_path / "again"
    run("-q", "corpus", "export", tiny, "--format", "webdataset", "-o", again, "--frames-per-shard", 10)
    for shard in json.loads((out / "index.json").read_text())["shards"]:
        assert (out / shard["file"]).read_bytes() == (again / shard["file"]).read_bytes()


def test_a_null_stereo_map_is_left_out_and_reads_back_as_none(null_stereo_corpus, tmp_path):
    out = tmp_path / "null"
    run("-q", "corpus", "export", null_stereo_corpus, "--format", "webdataset", "-o", out)
    first = next(iter(WebDatasetCorpus(out)))
    assert "egospace_stereo.npy" not in first.members and first.egospace_stereo is None
    assert_same_sample(Corpus(null_stereo_corpus)[0].load(), first.load(), first.key)


def test_bad_uses_are_refused_with_one_line(tiny, tmp_path):
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    cases = [
        (["corpus", "export", tiny, "--format", "zip", "-o", tmp_path / "x"], 2, "--format must be webdataset"),
        (["corpus", "export", tiny, "--format", "webdataset", "-o", foreign], 1, "notes.txt"),
        (["corpus", "export", tmp_path, "--format", "webdataset", "-o", tmp_path / "y"], 1, "manifest.jsonl: missing"),
        (["corpus", "export", tiny, "--format", "webdataset", "-o", tmp_path / "z", "--frames-per-shard", 0], 1,
         "--frames-per-shard: 0 must lie in"),
    ]
    for arguments, status, words in cases:
        result = subprocess.run([binary(), *map(str, arguments)], capture_output=True, text=True)
        assert result.returncode == status, result.stderr
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and words in lines[0], result.stderr
