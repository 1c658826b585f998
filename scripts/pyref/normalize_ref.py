"""Reference curve normalization and effect size for the steerfeel-style interop test.

Usage: normalize_ref.py DATA.csv OUT.json
DATA.csv: one event per row, no header: ln R, feature value, latent style index (0, 1, 2).
OUT.json: mean_coefficients (numpy.polyfit degree 2, in powers of ln R, lowest first),
log_scale_coefficients (half of numpy.polyfit of ln e^2 of the residuals, shifted by
-E[ln chi^2_1], lowest first), eta_squared (one-way ANOVA eta^2 of the style, from
scipy.stats.f_oneway's F).
"""
import json
import sys

import numpy as np
from scipy import stats
from scipy.special import digamma


def main() -> None:
    data = np.loadtxt(sys.argv[1], delimiter=",", ndmin=2)
    l, y, g = data[:, 0], data[:, 1], data[:, 2].astype(int)
    mean = np.polyfit(l, y, 2)
    residuals = y - np.polyval(mean, l)
    log_sq = np.polyfit(l, np.log(residuals**2), 2)
    # E[ln z^2] for a standard normal z: digamma(1/2) + ln 2.
    e_log_chi2 = digamma(0.5) + np.log(2.0)
    log_scale = 0.5 * log_sq
    log_scale[-1] -= 0.5 * e_log_chi2
    groups = [y[g == k] for k in range(3)]
    f, _ = stats.f_oneway(*groups)
    df_between, df_within = 2, len(y) - 3
    eta2 = f * df_between / (f * df_between + df_within)
    out = {
        "mean_coefficients": mean[::-1].tolist(),
        "log_scale_coefficients": log_scale[::-1].tolist(),
        "eta_squared": float(eta2),
        "e_log_chi2": float(e_log_chi2),
    }
    with open(sys.argv[2], "w", encoding="utf-8") as fh:
        json.dump(out, fh)


if __name__ == "__main__":
    main()
