"""Reference for the FCM ceiling (steerfeel-style `ceiling::fcm_on_parameters`): numpy and
scikit-fuzzy, written from the module's docs, not from the Rust code.

Usage: fcm_ceiling_ref.py DRAWS.csv M OUT.json
DRAWS.csv: header `population,set,style,p0,p1,...`; `set` is `train` or `new`, `style` 0/1/2
(aggressive / normal / conservative), the parameters follow.
Per population: min-max scale on the training rows, FCM (c = 3, m = M, error 1e-6, at most 1 000
iterations, skfuzzy's own random start), name the clusters by the permutation that agrees best
with the training rows' styles, call each new row by its memberships to the centres.
OUT.json: {"populations": [...], "training_agreement": [...], "new_accuracy": [...]}.
"""
import csv
import itertools
import json
import sys

import numpy as np
import skfuzzy


def main() -> None:
    m = float(sys.argv[2])
    rows = {}
    with open(sys.argv[1], encoding="utf-8") as f:
        for r in csv.DictReader(f):
            params = [float(v) for k, v in r.items() if k.startswith("p")]
            rows.setdefault(int(r["population"]), {"train": [], "new": []})[r["set"]].append(
                (params, int(r["style"]))
            )
    out = {"populations": [], "training_agreement": [], "new_accuracy": []}
    for pop in sorted(rows):
        x = np.array([p for p, _ in rows[pop]["train"]])
        y = np.array([s for _, s in rows[pop]["train"]])
        xn = np.array([p for p, _ in rows[pop]["new"]])
        yn = np.array([s for _, s in rows[pop]["new"]])
        lo, span = x.min(axis=0), x.max(axis=0) - x.min(axis=0)
        span[span == 0] = 1.0
        z, zn = (x - lo) / span, (xn - lo) / span
        cntr, u, *_ = skfuzzy.cmeans(z.T, 3, m, error=1e-6, maxiter=1000, seed=pop)
        un, *_ = skfuzzy.cmeans_predict(zn.T, cntr, m, error=1e-6, maxiter=1000)
        k, kn = u.argmax(axis=0), un.argmax(axis=0)
        best = max(itertools.permutations(range(3)), key=lambda p: np.mean(np.array(p)[k] == y))
        name = np.array(best)
        out["populations"].append(pop)
        out["training_agreement"].append(float(np.mean(name[k] == y)))
        out["new_accuracy"].append(float(np.mean(name[kn] == yn)))
    with open(sys.argv[3], "w", encoding="utf-8") as f:
        json.dump(out, f)


if __name__ == "__main__":
    main()
