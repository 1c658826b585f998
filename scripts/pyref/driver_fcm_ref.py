"""Reference for FCM over the drivers (steerfeel-style `ClusterUnit::Drivers`): numpy and
scikit-fuzzy, written from crates/style/README.md, not from the Rust code.

Usage: driver_fcm_ref.py POINTS.csv DRIVERS.txt U0.csv M ERROR MAXITER OUT.json
POINTS.csv: the kept events' projected points (N x 3), in training order.
DRIVERS.txt: one driver id per line, the events' drivers in the same order.
U0.csv: the initial memberships of the drivers (D x 3), in the order drivers first appear.
OUT.json: driver_ids, driver_points (D x 3), centers (3 x 3), iterations, event_u (N x 3),
driver_u (D x 3).
"""
import json
import sys

import numpy as np
import skfuzzy


def main() -> None:
    points = np.loadtxt(sys.argv[1], delimiter=",", ndmin=2)
    with open(sys.argv[2], encoding="utf-8") as f:
        drivers = [line.strip() for line in f if line.strip()]
    u0 = np.loadtxt(sys.argv[3], delimiter=",", ndmin=2)
    m, error, maxiter = float(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6])
    assert len(drivers) == len(points)
    # Drivers in the order they first appear; each one's mean point.
    ids = list(dict.fromkeys(drivers))
    labels = np.array([ids.index(d) for d in drivers])
    driver_points = np.array([points[labels == j].mean(axis=0) for j in range(len(ids))])
    cntr, u, _u0, _d, _jm, p, _fpc = skfuzzy.cmeans(
        driver_points.T, c=u0.shape[1], m=m, error=error, maxiter=maxiter, init=u0.T.copy()
    )
    # Every event's memberships to those fixed centres.
    event_u, _u0, _d, _jm, _p, _fpc = skfuzzy.cmeans_predict(
        points.T, cntr, m, error=error, maxiter=maxiter
    )
    out = {
        "driver_ids": ids,
        "driver_points": driver_points.tolist(),
        "centers": cntr.tolist(),
        "iterations": int(p),
        "driver_u": u.T.tolist(),
        "event_u": event_u.T.tolist(),
        "skfuzzy_version": skfuzzy.__version__,
    }
    with open(sys.argv[7], "w", encoding="utf-8") as f:
        json.dump(out, f)


if __name__ == "__main__":
    main()
