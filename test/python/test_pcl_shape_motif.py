"""The Python module against the apps: same models and results, bad input as
exceptions, the GIL released in batches, no leak over many calls.

Run by CTest (test/python/CMakeLists.txt) with PYTHONPATH at the build's
python folder and the apps' paths in the environment."""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import pcl_shape_motif as psm

FIXTURE = os.environ["PCL_SHAPE_MOTIF_TEST_FIXTURE"]  # test/data/mosd_objects
APPS = os.environ["PCL_SHAPE_MOTIF_APPS"]  # the build's apps folder
FILES = sorted(os.path.join(FIXTURE, c, f) for c in ("box", "can") for f in os.listdir(os.path.join(FIXTURE, c)))[::8]


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """A small synthetic dataset, a model trained on it by the app and one by the module."""
    root = tmp_path_factory.mktemp("psm")
    dataset = str(root / "ds")
    psm.synthetic.generate(dataset, seed=3, scans_per_category=4, instances_per_category=2, threads=2)
    app_model = str(root / "app.smh")
    subprocess.run([os.path.join(APPS, "shape_motif_train"), "--dataset", dataset, "--model", app_model,
                    "--threads", "2"], check=True, capture_output=True)
    model = psm.train(dataset, threads=2)
    py_model = str(root / "py.smh")
    model.save(py_model)
    return {"root": root, "dataset": dataset, "app_model": app_model, "py_model": py_model, "model": model}


def test_train_gives_the_apps_model_bytes(work):
    with open(work["app_model"], "rb") as a, open(work["py_model"], "rb") as b:
        assert a.read() == b.read()
    m = work["model"]
    ds = work["dataset"]
    assert m.categories == sorted(d for d in os.listdir(ds) if os.path.isdir(os.path.join(ds, d)))
    assert m.parameters["sigma"] > 0 and m.parameters["description_levels"] == [1, 2, 3]


def test_classify_matches_the_classify_app_bit_for_bit(work):
    out = subprocess.run([os.path.join(APPS, "shape_motif_classify"), "--model", work["app_model"], "--json"] + FILES,
                         check=True, capture_output=True, text=True).stdout.splitlines()
    model = psm.Model.load(work["app_model"])
    batch = model.classify_batch([psm.read_pcd(f)[0] for f in FILES], threads=2)
    for line, path, from_batch in zip(out, FILES, batch):
        app = json.loads(line)
        points, viewpoint = psm.read_pcd(path)
        r = model.classify(points, viewpoint["origin"], viewpoint["orientation"])
        for got in (r, from_batch):
            assert got.label == app["label"], path
            assert got.confidence == app["confidence"], path
            assert got.familiarity == app["familiarity"], path
            assert got.responses == app["responses"], path
            assert got.segments == app["segments"], path


def test_arrays_of_any_layout_give_the_same_result(work):
    model = work["model"]
    points = psm.read_pcd(FILES[0])[0]
    ref = model.classify(points)
    wide = np.hstack([points, np.ones((len(points), 2), np.float32)])
    for variant in (points.astype(np.float64), np.asfortranarray(points), wide, wide[:, :4]):
        r = model.classify(variant)
        assert (r.label, r.confidence, r.responses) == (ref.label, ref.confidence, ref.responses)
    ids = model.classify(points, segment_ids=True).segment_ids
    assert ids.shape == (len(points),) and ids.min() >= 0 and ids.max() + 1 == ref.segments


def test_bad_input_raises_the_librarys_message(work, tmp_path):
    model = work["model"]
    for bad, text in ((np.zeros((0, 3), np.float32), "empty"), (np.full((9, 3), np.nan), "finite"),
                      (np.zeros((5, 2)), "shape"), (np.zeros((5, 3), np.int64), "float32 or float64"),
                      ([[0.0, 0.0, 1.0]], "numpy array")):
        with pytest.raises(ValueError, match=text):
            model.classify(bad)
    with pytest.raises(ValueError, match="cloud 1"):
        model.classify_batch([psm.read_pcd(FILES[0])[0], np.zeros((0, 3), np.float32)])
    with pytest.raises(ValueError, match="sensor_orientation"):
        model.classify(psm.read_pcd(FILES[0])[0], sensor_orientation=(0, 0, 0))
    with pytest.raises(OSError):
        psm.Model.load(str(tmp_path / "missing.smh"))
    corrupt = tmp_path / "corrupt.smh"
    with open(work["py_model"], "rb") as f:
        corrupt.write_bytes(f.read()[:1000])
    with pytest.raises(ValueError):
        psm.Model.load(str(corrupt))
    with pytest.raises(OSError):
        psm.read_pcd(str(tmp_path / "missing.pcd"))
    (tmp_path / "not.pcd").write_text("not a point cloud\n")
    with pytest.raises(ValueError):
        psm.read_pcd(str(tmp_path / "not.pcd"))
    with pytest.raises(TypeError, match="unknown parameter"):
        psm.train(work["dataset"], sigmaa=0.1)
    with pytest.raises(ValueError, match="sigma"):
        psm.train(work["dataset"], sigma=-1.0)
    with pytest.raises(OSError):
        psm.train(str(tmp_path / "no_such_folder"))
    with pytest.raises(OSError):
        model.save(str(tmp_path / "no_such_folder" / "m.smh"))


def test_train_from_arrays_learn_and_merge(work):
    clouds, labels = [], []
    for c in ("box", "can"):
        for f in sorted(os.listdir(os.path.join(FIXTURE, c)))[:4]:
            clouds.append(psm.read_pcd(os.path.join(FIXTURE, c, f))[0])
            labels.append(c)
    model = psm.train(clouds, labels, threads=2)
    assert model.categories == ["box", "can"]
    assert model.classify(clouds[0]).best == "box"
    psm.learn(model, clouds[:1], ["can"])  # the paper's incremental learning
    with pytest.raises(ValueError, match="not one of the categories"):
        psm.learn(model, clouds[:1], ["teddy"])
    with pytest.raises(ValueError, match="one label per cloud"):
        psm.train(clouds, labels[:-1])
    merged = psm.merge([model])
    assert merged.categories == model.categories
    with pytest.raises(ValueError):
        psm.merge([model, work["model"]])  # another dictionary


def test_batches_release_the_gil(work):
    """While one Python thread is inside classify_batch, another runs Python code."""
    model = work["model"]
    clouds = [psm.read_pcd(f)[0] for f in FILES] * 3
    ticks, window = [], {}

    def ticker(stop):
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    stop = threading.Event()
    t = threading.Thread(target=ticker, args=(stop,))
    t.start()
    time.sleep(0.01)
    window["start"] = time.monotonic()
    model.classify_batch(clouds, threads=1)
    window["end"] = time.monotonic()
    stop.set()
    t.join()
    inside = [x for x in ticks if window["start"] + 0.01 < x < window["end"] - 0.01]
    assert window["end"] - window["start"] > 0.1
    assert len(inside) > 10, "no Python ran while classify_batch worked: the GIL was held"


def test_many_calls_do_not_leak(work):
    model = work["model"]
    small = psm.read_pcd(FILES[0])[0][::20].copy()

    def rss_kib():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024

    for _ in range(200):
        model.classify(small)
    before = rss_kib()
    for i in range(10000):
        if i % 20 == 0:
            model.classify(small)
        else:
            with pytest.raises(ValueError):
                model.classify(np.zeros((3, 2), np.float32))
        psm.Model.categories.__get__(model)
    after = rss_kib()
    assert after - before < 20 * 1024, f"RSS grew by {after - before} KiB over 10,000 calls"


def test_open3d_points_in_colours_by_segment_out(work):
    """doc/python.md's Open3D snippet (Debian's python3-open3d)."""
    o3d = pytest.importorskip("open3d", reason="python3-open3d is not installed: the Open3D interop is not tested")
    model = work["model"]
    cloud = o3d.io.read_point_cloud(FILES[0])
    points = np.asarray(cloud.points)
    assert points.dtype == np.float64
    r = model.classify(points, segment_ids=True)
    ref = model.classify(psm.read_pcd(FILES[0])[0])
    assert (r.label, r.confidence, r.responses) == (ref.label, ref.confidence, ref.responses)
    colors = np.random.default_rng(0).random((r.segments + 1, 3))
    cloud.colors = o3d.utility.Vector3dVector(colors[r.segment_ids])
    assert len(cloud.colors) == len(cloud.points)
