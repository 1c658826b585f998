"""Reference speed-choice features for the steerfeel-style interop test.

Usage: speed_features_ref.py DATA.csv ON OFF MIN_DURATION EXIT_WINDOW TAU OUT.json
DATA.csv: one sample per row, no header: time (s), speed (m/s), |steering-wheel angle| (rad),
at a fixed sample rate.
OUT.json: events, one [approach_speed_max, approach_decel_max, exit_accel_max] per kept event,
and accel, the filtered speed derivative at every sample.

The derivative is written here with scipy.signal.lfilter (two first-order low passes with the
exact discretization 1 - exp(-dt / tau), the second on (v - v_lp) / tau), and the event rules
from crates/style/README.md ("Steering events", "Table 1 features (vector order)"), not from the
Rust code.
"""
import json
import sys

import numpy as np
from scipy.signal import lfilter


def low_pass(x: np.ndarray, alpha: float, initial: float) -> np.ndarray:
    """y_k = y_(k-1) + alpha (x_k - y_(k-1)) for k >= 1, y_0 = initial."""
    y = np.empty_like(x)
    y[0] = initial
    zi = np.array([(1.0 - alpha) * initial])
    y[1:], _ = lfilter([alpha], [1.0, -(1.0 - alpha)], x[1:], zi=zi)
    return y


def main() -> None:
    data = np.loadtxt(sys.argv[1], delimiter=",", ndmin=2)
    on, off, min_duration, exit_window, tau = (float(a) for a in sys.argv[2:7])
    t, v, angle = data[:, 0], data[:, 1], data[:, 2]
    dt = float(np.median(np.diff(t)))
    alpha = 1.0 - np.exp(-dt / tau)
    v_lp = low_pass(v, alpha, v[0])
    accel = low_pass((v - v_lp) / tau, alpha, 0.0)
    accel[0] = 0.0
    # Every closed event: opening index, closing index (first sample below `off`).
    spans = []
    open_at_end = None  # an event still open when the log ends: its opening ends a window too
    i, n = 0, len(t)
    while i < n:
        if angle[i] <= on:
            i += 1
            continue
        end = i + 1
        while end < n and angle[end] >= off:
            end += 1
        if end == n:
            open_at_end = i
            break
        spans.append((i, end))
        i = end + 1
    events = []
    approach_start = 0
    for j, (o, c) in enumerate(spans):
        if t[c - 1] - t[o] < min_duration:
            continue
        if j + 1 < len(spans):
            next_open = spans[j + 1][0]
        elif open_at_end is not None:
            next_open = open_at_end
        else:
            next_open = n
        late = [k for k in range(c + 1, next_open) if t[k] > t[c - 1] + exit_window]
        if late:
            x = late[0]
        elif next_open < n:
            x = next_open
        else:
            break
        events.append(
            [
                float(v[approach_start : o + 1].max()),
                float((-accel[approach_start:c]).max()),
                float(accel[o:x].max()),
            ]
        )
        approach_start = c
    with open(sys.argv[7], "w", encoding="utf-8") as fh:
        json.dump({"events": events, "accel": accel.tolist()}, fh)


if __name__ == "__main__":
    main()
