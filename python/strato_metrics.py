"""strato_core::MetricsAccumulator (core/src/metrics.rs) in Python, fed a chunk of samples at a
time: left Riemann sums in sample order (numpy's add.accumulate is a sequential left fold, never
pairwise), the same grouping of every float operation, f64::max's NaN rule for the peaks (fmax),
and the same settling-time rule (the time of the first sample after the last one with
|zeta_e| >= threshold, the final state counting too). The results are bit for bit core's."""
import math

import numpy as np

THRESHOLDS = (1.0, 0.1)


def _fold_sum(start, values):
    """start + v0 + v1 + ... left to right, as `acc += v` in a loop."""
    return float(np.add.accumulate(np.concatenate(([start], values)))[-1])


def position_norm(e):
    """|zeta_e| per sample of an (n, >=3) array: sqrt(e0 e0 + e1 e1 + e2 e2) in that order."""
    return np.sqrt(e[:, 0] * e[:, 0] + e[:, 1] * e[:, 1] + e[:, 2] * e[:, 2])


class MetricsAccumulator:
    """Accumulates the metrics of one run chunk by chunk in constant memory."""

    def __init__(self, dt):
        self.dt = dt
        self.iae = [0.0, 0.0]
        self.itae = [0.0, 0.0]
        self.ise = [0.0, 0.0]
        self.peak = np.zeros(6)
        self.tv = [0.0] * 6
        self.prev_u = None
        self.settle = [0.0, 0.0]  # Some(0.0) in core; None = not settled
        self.samples = 0

    def record(self, t, e, u):
        """Adds samples t_k (n,), e1(t_k) (n, 6) and sat(u_k) (n, 6), in sample order."""
        n = len(t)
        if n == 0:
            return
        dt = self.dt
        a = np.abs(e)
        pos = a[:, 0] + a[:, 1] + a[:, 2]
        att = a[:, 3] + a[:, 4] + a[:, 5]
        self.iae[0] = _fold_sum(self.iae[0], dt * pos)
        self.iae[1] = _fold_sum(self.iae[1], dt * att)
        self.itae[0] = _fold_sum(self.itae[0], dt * t * pos)  # (dt * t) * pos, as in Rust
        self.itae[1] = _fold_sum(self.itae[1], dt * t * att)
        self.ise[0] = _fold_sum(self.ise[0], dt * (u[:, 0] * u[:, 0] + u[:, 1] * u[:, 1] + u[:, 2] * u[:, 2]))
        self.ise[1] = _fold_sum(self.ise[1], dt * (u[:, 3] * u[:, 3] + u[:, 4] * u[:, 4] + u[:, 5] * u[:, 5]))
        self.peak = np.fmax(self.peak, np.fmax.reduce(np.abs(u), axis=0))
        steps = np.abs(np.diff(u if self.prev_u is None else np.vstack((self.prev_u, u)), axis=0))
        for i in range(6):
            self.tv[i] = _fold_sum(self.tv[i], steps[:, i])
        self.prev_u = u[-1].copy()
        norm = position_norm(e)
        for i, thr in enumerate(THRESHOLDS):
            bad = np.flatnonzero(~(norm < thr))
            if len(bad):
                last = bad[-1]
                # Settled again from the next sample on, or not at all if the last one was bad.
                self.settle[i] = float(t[last + 1]) if last + 1 < n else None
            elif self.settle[i] is None:
                self.settle[i] = float(t[0])
        self.samples += n

    def finish(self, t_end, e_final):
        """The metrics (keys of `strato simulate --json`) with e1 at t_end as the final error."""
        settle = list(self.settle)
        pos = math.sqrt(e_final[0] * e_final[0] + e_final[1] * e_final[1] + e_final[2] * e_final[2])
        for i, thr in enumerate(THRESHOLDS):
            if not pos < thr:
                settle[i] = None
            elif settle[i] is None:
                settle[i] = t_end
        span = self.samples * self.dt
        return {
            "iae_pos": self.iae[0], "iae_att": self.iae[1],
            "itae_pos": self.itae[0], "itae_att": self.itae[1],
            "ise_force": self.ise[0], "ise_torque": self.ise[1],
            "final_error": [float(v) for v in e_final],
            "settle_1m": settle[0], "settle_0p1m": settle[1],
            "peak_u": [float(v) for v in self.peak],
            "tv_u": [v / span for v in self.tv] if span > 0.0 else [0.0] * 6,
        }
