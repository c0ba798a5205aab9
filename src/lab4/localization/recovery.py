"""Kidnap detection: does the belief still explain the detections?

Augmented MCL's test (Thrun, Burgard and Fox, Probabilistic Robotics, table 8.3) on the grid
filter's own predictive likelihood. Each measurement's fit is the log of p(z | belief) per
detection, with each factor's peak at 1 (MeasurementModel's units: 0 is a perfect fit, an outlier
of range and bearing log(eps^2) = -13.8 at eps = 1e-3; on lab4.bag the fit has median -1.3 and
1st percentile -3.2, whatever the range or the number of tags, since the factors are normalised
by their own spread). Two running averages of it are kept: a slow one (rate alpha_slow per
measurement) and a fast one (alpha_fast). While the fast average is within `ratio` of the slow
one (w_fast / w_slow >= ratio, the averages taken as geometric means of the likelihood) the
detections fit as they used to and nothing happens. Below it, the recent detections are far
less likely than the filter is used to: it may be lost (kidnapped, or a glitch of odometry), and
share() is AMCL's injection share 1 - w_fast / w_slow: the filter mixes that much of the global
belief (uniform over the area) into its prior and scores it, so the floor's states compete with
the belief. Why a ratio and not AMCL's every-time injection: one outlier drops the fast average
by alpha_fast x 12.5 (3.75 at 0.3) and only a second in a row takes it below log(0.01) = -4.6,
while the fast average's own swing on lab4.bag is 1.4 at most; and a grid filter that mixes in
the uniform belief scores every state of the grid, which is cheap once, not every step.

Both averages start as the plain mean of the fits so far (the rate is at least 1 / n), so the
first measurements, a global start's included, set them rather than a guessed value.
"""
import math


class Recovery(object):
    """The slow and fast averages of the measurements' fit and the injection share they give."""

    def __init__(self, alpha_slow=0.01, alpha_fast=0.3, ratio=0.01):
        for name, value in (('recovery_alpha_slow', alpha_slow),
                            ('recovery_alpha_fast', alpha_fast)):
            if not (math.isfinite(value) and 0.0 < value <= 1.0):
                raise ValueError('%s must be in (0, 1], got %r' % (name, value))
        if not (math.isfinite(ratio) and 0.0 <= ratio < 1.0):
            raise ValueError('recovery_ratio must be in [0, 1) (0 = never), got %r' % (ratio,))
        self.alpha_slow = alpha_slow
        self.alpha_fast = alpha_fast
        self.gap = math.log(ratio) if ratio > 0 else -math.inf
        self.reset()

    def reset(self):
        """Forget the averages (a new belief: its fit starts anew)."""
        self.count = 0
        self.slow = self.fast = 0.0

    def share(self, fit):
        """Take one measurement's fit (log likelihood per detection, <= 0); return the share of
        the global belief to mix into the prior: 0 while the detections fit."""
        self.count += 1
        rate = 1.0 / self.count
        self.slow += max(self.alpha_slow, rate) * (fit - self.slow)
        self.fast += max(self.alpha_fast, rate) * (fit - self.fast)
        gap = self.fast - self.slow
        return 1.0 - math.exp(gap) if gap < self.gap else 0.0
