"""Train on a folder or load a model, then classify PCD files:
python3 classify.py MODEL_OR_DATASET FILE.pcd..."""
import os
import sys

import pcl_shape_motif as psm

source, files = sys.argv[1], sys.argv[2:]
if os.path.isdir(source):  # a dataset folder DIR/<category>/*.pcd
    model = psm.train(source, threads=2)
else:  # a model file of shape_motif_train
    model = psm.Model.load(source)
print("categories:", ", ".join(model.categories))
for path in files:
    points, viewpoint = psm.read_pcd(path)  # (N, 3) float32, the sensor pose
    r = model.classify(points, viewpoint["origin"], viewpoint["orientation"])
    best = max(r.responses, key=r.responses.get)
    print(f"{path}: {r.label} (confidence {r.confidence:.3f}, "
          f"familiarity {r.familiarity:.3f}, best response {best})")
