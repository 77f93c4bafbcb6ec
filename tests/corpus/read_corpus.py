#!/usr/bin/env python3
"""A corpus read with numpy, OpenCV, pandas and xxhash alone, as docs/dataset.md promises.

Generates a small corpus with the futureloc binary (FUTURELOC_BIN), then checks every frame's files,
shapes, checksums and the geometry of its future without any of futureloc's code.
"""
import json
import os
import subprocess
import sys
import tempfile

import cv2
import numpy
import pandas
import xxhash


def main():
    binary = os.environ["FUTURELOC_BIN"]
    with tempfile.TemporaryDirectory() as tmp:
        config = os.path.join(tmp, "small.json")
        with open(config, "w") as f:
            json.dump({"scenes": {"street": 1}, "duration_s": 17, "width": 320, "height": 240,
                       "num_disparities": 48}, f)
        root = os.path.join(tmp, "corpus") + "/"
        subprocess.run([binary, "generate", "--preset", "tiny", "--config", config, "-o", root], check=True,
                       stdout=subprocess.DEVNULL)
        corpus = json.load(open(root + "corpus.json"))
        frames = pandas.read_json(root + "manifest.jsonl", lines=True)
        assert len(frames) == 5, len(frames)
        labels_seen = set()
        for _, r in frames.iterrows():
            for entry in r.files.values():
                data = open(root + entry["path"], "rb").read()
                assert len(data) == entry["bytes"], entry
                assert xxhash.xxh3_64_hexdigest(data) == entry["xxh3"], entry
            left = cv2.imread(root + r.left, cv2.IMREAD_COLOR)
            assert left.shape == (240, 320, 3) and left.dtype == numpy.uint8
            depth = cv2.imread(root + r.depth_exact, cv2.IMREAD_UNCHANGED)
            assert depth.shape == (240, 320) and depth.dtype == numpy.uint16
            assert (depth > 0).mean() > 0.3
            phi = numpy.load(root + r.egospace_exact)
            assert phi.shape == (32, 32) and phi.dtype == numpy.float32 and phi.min() >= 0 and phi.max() <= 2
            labels = numpy.load(root + r.labels_ground)
            assert labels.shape == (100, 100) and labels.dtype == numpy.uint8
            labels_seen |= set(numpy.unique(labels).tolist())
            # The future: camera coordinates back to the world with world_from_camera.
            world_from_camera = numpy.array(r.world_from_camera)
            camera = numpy.array(r.future_camera)
            world = numpy.array(r.future_world)
            back = (world_from_camera[:3, :3] @ camera.T).T + world_from_camera[:3, 3]
            assert numpy.abs(back - world).max() < 1e-6
            # The ego frame: Y the true ground normal, Z the optical axis on the ground.
            n = numpy.array(r.ground_plane_camera["normal"])
            z = numpy.array([0.0, 0.0, 1.0]) - n[2] * n
            z /= numpy.linalg.norm(z)
            x = numpy.cross(n, z)
            feet = -r.ground_plane_camera["eye_height"] * n
            ego = numpy.stack([(camera - feet) @ x, (camera - feet) @ z], axis=1)
            assert numpy.abs(ego - numpy.array(r.future_ego)).max() < 1e-6
        # The pedestrian tracks in the ETH/UCY text format, read back with pandas alone.
        tracks = os.path.join(tmp, "tracks")
        subprocess.run([binary, "corpus", "export", root, "--format", "ethucy", "-o", tracks], check=True,
                       stdout=subprocess.DEVNULL)
        legend = json.load(open(os.path.join(tracks, "tracks.json")))
        assert legend["rate_hz"] == 2.5 and legend["frame_step"] == 10
        for unit in legend["units"]:
            table = pandas.read_csv(os.path.join(tracks, unit["file"]), sep="\t", header=None,
                                    names=["frame", "id", "x", "y"])
            episode = json.load(open(root + "episodes/" + unit["unit"] + "/episode.json"))
            people = {1: episode["wearer"]["feet"]}
            for person in unit["crowd"]:
                people[person["id"]] = episode["crowd"][person["id"] - 2]["feet"]
            assert sorted(table["id"].unique().tolist()) == sorted(people), unit
            assert (table["frame"].diff().fillna(0) >= 0).all(), "sorted by frame"
            for row in table.itertuples():
                step = int(row.frame) // 10 * 12  # 2.5 Hz steps of the 30 Hz episode
                feet = people[int(row.id)][step]
                assert abs(row.x - feet[0]) < 1e-3 and abs(row.y - feet[2]) < 1e-3, (unit["unit"], row)
            assert len(table) == unit["steps"] * len(people)
        codes = corpus["ground_labels"]
        assert codes["visible"] in labels_seen and codes["outside_view"] in labels_seen, labels_seen
    print("read with numpy, OpenCV, pandas and xxhash, and the ETH/UCY tracks with pandas: ok")


if __name__ == "__main__":
    sys.exit(main())
