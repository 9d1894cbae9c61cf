"""strato_core::MetricsAccumulator (core/src/metrics.rs) in Python, operation for operation:
left Riemann sums over the samples in sample order, the same grouping of every float operation,
Rust's NaN-ignoring f64::max for the peaks, and the same settling-time rule (the time of the
first sample after the last one with |zeta_e| >= threshold, the final state counting too)."""
import math

THRESHOLDS = (1.0, 0.1)


def _max(a, b):
    # f64::max returns the other operand when one is NaN.
    if a != a:
        return b
    if b != b:
        return a
    return a if a >= b else b


class MetricsAccumulator:
    """Accumulates the metrics of one run sample by sample in constant memory."""

    __slots__ = ("dt", "iae_pos", "iae_att", "itae_pos", "itae_att", "ise_force", "ise_torque",
                 "peak", "tv", "prev_u", "settle", "samples")

    def __init__(self, dt):
        self.dt = dt
        self.iae_pos = self.iae_att = 0.0
        self.itae_pos = self.itae_att = 0.0
        self.ise_force = self.ise_torque = 0.0
        self.peak = [0.0] * 6
        self.tv = [0.0] * 6
        self.prev_u = None
        self.settle = [0.0, 0.0]  # Some(0.0) in core; None = not settled
        self.samples = 0

    @staticmethod
    def _note(settle, t, e):
        pos = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
        for i, thr in enumerate(THRESHOLDS):
            if not pos < thr:
                settle[i] = None
            elif settle[i] is None:
                settle[i] = t

    def record(self, t, e, u):
        """Adds sample k at t_k with error e1(t_k) and applied input sat(u_k)."""
        dt = self.dt
        pos = abs(e[0]) + abs(e[1]) + abs(e[2])
        att = abs(e[3]) + abs(e[4]) + abs(e[5])
        self.iae_pos += dt * pos
        self.iae_att += dt * att
        self.itae_pos += dt * t * pos
        self.itae_att += dt * t * att
        self.ise_force += dt * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
        self.ise_torque += dt * (u[3] * u[3] + u[4] * u[4] + u[5] * u[5])
        peak, tv, prev = self.peak, self.tv, self.prev_u
        for i in range(6):
            peak[i] = _max(peak[i], abs(u[i]))
            if prev is not None:
                tv[i] += abs(u[i] - prev[i])
        self.prev_u = tuple(u)
        self._note(self.settle, t, e)
        self.samples += 1

    def finish(self, t_end, e_final):
        """The metrics (keys of `strato simulate --json`) with e1 at t_end as the final error."""
        settle = list(self.settle)
        self._note(settle, t_end, e_final)
        span = self.samples * self.dt
        return {
            "iae_pos": self.iae_pos, "iae_att": self.iae_att,
            "itae_pos": self.itae_pos, "itae_att": self.itae_att,
            "ise_force": self.ise_force, "ise_torque": self.ise_torque,
            "final_error": list(e_final),
            "settle_1m": settle[0], "settle_0p1m": settle[1],
            "peak_u": list(self.peak),
            "tv_u": [v / span for v in self.tv] if span > 0.0 else [0.0] * 6,
        }
