#!/usr/bin/env bash
# The README's main job on the embedded default: generate the synthetic
# seven-category dataset (7 x 264 scans of 40 instances per category), run the
# paper's evaluation protocol with every method, print the error table and
# write the JSON and HTML reports. Every method's models trained on the
# synthetic splits also classify the committed real fixture (96 Kinect objects
# from mOSD, test/data/mosd_objects): the "extra-test" column and lines. The
# shape_motif models also learn 1, 3 and 10 of those real objects per category
# (the paper's incremental learning) from half of the fixture's scenes and
# label the other half: the incremental-learning curve. Last, the model
# trained on the whole synthetic dataset finds and labels the objects of the
# four committed real scenes (test/data/mosd_scenes, paper Fig. 1).
# Usage: bash cmake/run_default.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")/.." && pwd)
out="$build/default_run"
mkdir -p "$out"
"$build/apps/shape_motif_synth" --out "$out/dataset" --threads 2 --preview "$out/dataset_preview.png"
"$build/apps/shape_motif_synth" --out "$out/unknown" --unknown 10 --threads 2
"$build/apps/shape_motif_eval" --dataset "$out/dataset" --threads 2 \
  --extra-test "$here/test/data/mosd_objects" --unknown "$out/unknown" --incremental-curve 1,3,10 \
  --report "$out/report.json" --html "$out/report.html"
"$build/apps/shape_motif_train" --dataset "$out/dataset" --model "$out/model.smh" --threads 2
mkdir -p "$out/scenes"
"$build/apps/shape_motif_scene" --model "$out/model.smh" --scenes "$here/test/data/mosd_scenes" \
  --kinds "$here/test/data/mosd_learn_kinds.csv" --ground-truth --out "$out/scenes" --report "$out/scenes.json" \
  --threads 2
echo "dataset preview: $out/dataset_preview.png"
echo "JSON report:     $out/report.json"
echo "HTML report:     $out/report.html"
echo "scenes:          $out/scenes.json (labelled scenes in $out/scenes)"
