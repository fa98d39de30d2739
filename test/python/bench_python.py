"""Benchmark (not a test): Model.classify from Python against shape_motif_classify,
and classify_batch with 1 and 2 threads, on the committed real fixture.

PYTHONPATH=build/python python3 test/python/bench_python.py MODEL.smh build/apps"""
import glob
import os
import subprocess
import sys
import time

import pcl_shape_motif as psm

model_path, apps = sys.argv[1], sys.argv[2]
here = os.path.dirname(os.path.abspath(__file__))
files = sorted(glob.glob(os.path.join(here, "..", "data", "mosd_objects", "*", "*.pcd")))
model = psm.Model.load(model_path)


def app(n):
    start = time.perf_counter()
    subprocess.run([os.path.join(apps, "shape_motif_classify"), "--model", model_path, "--threads", "1"] + files[:n],
                   check=True, capture_output=True)
    return time.perf_counter() - start


def python():
    start = time.perf_counter()
    for f in files:
        points, viewpoint = psm.read_pcd(f)
        model.classify(points, viewpoint["origin"], viewpoint["orientation"])
    return time.perf_counter() - start


for rep in range(3):  # alternating, so that the machine's noise hits both
    per_app = (app(len(files)) - app(1)) / (len(files) - 1) * 1000  # the model load subtracted
    per_python = python() / len(files) * 1000
    print(f"rep {rep}: shape_motif_classify {per_app:.2f} ms/object, Python {per_python:.2f} ms/object")
clouds = [psm.read_pcd(f)[0] for f in files]
for rep in range(2):
    start = time.perf_counter()
    model.classify_batch(clouds, threads=1)
    one = time.perf_counter() - start
    start = time.perf_counter()
    model.classify_batch(clouds, threads=2)
    two = time.perf_counter() - start
    print(f"classify_batch: 1 thread {one:.2f} s, 2 threads {two:.2f} s, {one / two:.2f} times faster")
