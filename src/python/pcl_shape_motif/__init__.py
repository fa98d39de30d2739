"""pcl_shape_motif: shape categories of object point clouds from numpy arrays.

The C++ library (Mueller & Birk's hierarchical shape motifs on PCL) behind a
small API: Model.load / save, train, classify, classify_batch, learn, merge,
read_pcd and synthetic.generate. See doc/python.md.
"""
from ._core import Model, Result, learn, merge, read_pcd, synthetic, train

__all__ = ["Model", "Result", "learn", "merge", "read_pcd", "synthetic", "train"]
