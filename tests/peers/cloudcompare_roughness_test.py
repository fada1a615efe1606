#!/usr/bin/python3
"""CloudCompare's ROUGH tool (run headless) against `phenorig roughness` on the same clouds.

Usage: cloudcompare_roughness_test.py PATH/TO/phenorig

A canopy-like surface in UTM coordinates (a wavy top with 1 cm noise, as a plot's canopy), and
a sparse scatter where some points have fewer than 3 neighbours in the sphere. CloudCompare
fits the same plane (its neighbours within the radius, the point left out); the values it
writes have 6 decimals, and a neighbour that lies at the sphere's edge to float precision can
fall in for one and out for the other, so: at least 99.9 % of points within 1e-5 m, every one
within 1e-3 m, NaN at the same points (but for a few with exactly 3 neighbours, see below), and canopy roughness (IQR^median) within 1e-5 relative.
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.spatial import cKDTree

EAST, NORTH = 712000.0, 4934000.0


def cloudcompare(path, radius):
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    subprocess.run(["CloudCompare", "-SILENT", "-NO_TIMESTAMP", "-C_EXPORT_FMT", "ASC", "-PREC", "6", "-SEP", "SPACE",
                    "-ADD_HEADER", "-EXT", "txt", "-O", "-GLOBAL_SHIFT", "AUTO", path, "-ROUGH", str(radius)],
                   check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    out = path[:-len(".xyz")] + "_ROUGHNESS_KERNEL_%s.txt" % radius
    return np.loadtxt(out, comments="//")


def ours(phenorig, path, radius, folder):
    labelled = os.path.join(folder, "ours.csv")
    r = subprocess.run([phenorig, "roughness", path, "--radius", str(radius), "--out", labelled],
                       check=True, capture_output=True, text=True)
    table = np.genfromtxt(labelled, delimiter=",", names=True)
    return json.loads(r.stdout), table


def compare(name, phenorig, xyz, radius, folder):
    path = os.path.join(folder, name + ".xyz")
    np.savetxt(path, xyz, fmt="%.6f")
    cc = cloudcompare(path, radius)
    report, table = ours(phenorig, path, radius, folder)
    assert len(table) == len(cc) == len(xyz), (len(table), len(cc), len(xyz))
    # Our output is in Morton order: match by position (both keep 0.1 mm or better).
    local = np.c_[table["x"] - EAST, table["y"] - NORTH, table["z"]]
    d, index = cKDTree(local).query(cc[:, :3] - [EAST, NORTH, 0])
    assert d.max() < 2e-4, "points moved: %g m" % d.max()
    mine, theirs = table["point_roughness"][index], cc[:, 3]
    # Neighbours in the sphere, the point left out. CloudCompare also leaves a few points with
    # exactly 3 neighbours without a value (its own three-point plane case); we fit those.
    tree = cKDTree(cc[:, :3] - [EAST, NORTH, 0])
    count = np.array([len(n) - 1 for n in tree.query_ball_point(cc[:, :3] - [EAST, NORTH, 0], radius)])
    assert np.array_equal(np.isnan(mine), count < 3), "%s: NaN here where 3 neighbours are" % name
    differ = np.isnan(mine) != np.isnan(theirs)
    assert np.all(count[differ] == 3), "%s: NaN differs at points with %s neighbours" % (name, set(count[differ]))
    ok = ~np.isnan(theirs)
    diff = np.abs(mine[ok] - theirs[ok])
    within = (diff <= 1e-5).mean()
    print("%s: %d points, %d without a plane; |ours - CloudCompare|: median %.2g m, max %.2g m, %.4f %% within 1e-5 m"
          % (name, len(cc), (~ok).sum(), np.median(diff), diff.max(), 100 * within))
    assert within >= 0.999, "%s: only %.3f %% of points within 1e-5 m" % (name, 100 * within)
    assert diff.max() <= 1e-3, "%s: a point differs by %g m" % (name, diff.max())
    # CR from CloudCompare's values where both have one (the same set on a dense canopy).
    both = ok & ~np.isnan(mine)
    q1, median, q3 = np.percentile(theirs[both], [25, 50, 75])
    cr = (q3 - q1) ** median
    if differ.any():
        q1, median, q3 = np.percentile(mine[~np.isnan(mine)], [25, 50, 75])
        print("%s: %d points with 3 neighbours have no value in CloudCompare; CR compared on ours" % (name, differ.sum()))
        cr = (q3 - q1) ** median
    print("%s: canopy roughness %.7f here, %.7f from CloudCompare's values" % (name, report["canopy_roughness"], cr))
    assert abs(report["canopy_roughness"] - cr) <= 1e-5 * cr, (report["canopy_roughness"], cr)
    assert abs(report["point_roughness_median_m"] - median) <= 1e-6
    assert abs(report["point_roughness_iqr_m"] - (q3 - q1)) <= 2e-6
    assert report["points_without_plane"] == int((count < 3).sum())


def main():
    phenorig = sys.argv[1]
    rng = np.random.default_rng(7)
    with tempfile.TemporaryDirectory() as folder:
        n = 40000
        x, y = rng.uniform(0, 3, n), rng.uniform(0, 1.5, n)
        z = 0.45 + 0.12 * np.sin(5 * x) * np.cos(4 * y) + rng.normal(0, 0.01, n)
        compare("canopy", phenorig, np.c_[x + EAST, y + NORTH, z], 0.1, folder)
        m = 3000
        sparse = np.c_[rng.uniform(0, 3, m) + EAST, rng.uniform(0, 3, m) + NORTH, rng.uniform(0, 0.3, m)]
        compare("sparse", phenorig, sparse, 0.1, folder)
    print("cloudcompare roughness: agreed")


if __name__ == "__main__":
    main()
