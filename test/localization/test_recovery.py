import math

import pytest

from lab4.localization.recovery import Recovery

# A fit as lab4.bag's detections give (median -1.3 per detection) and an outlier of range and
# bearing (log(1e-3 ** 2)).
GOOD, OUTLIER = -1.3, math.log(1e-6)


def test_fitting_detections_mix_in_nothing():
    r = Recovery()
    assert [r.share(GOOD + 0.5 * (-1) ** n) for n in range(200)] == [0.0] * 200


def test_one_outlier_is_not_a_kidnap_two_in_a_row_are():
    r = Recovery(alpha_slow=0.01, alpha_fast=0.3, ratio=0.01)
    for _ in range(50):
        r.share(GOOD)
    # Outliers among fitting detections (3 % of wrong ids, say) are not a kidnap.
    for _ in range(5):
        assert r.share(OUTLIER) == 0.0
        assert [r.share(GOOD) for _ in range(3)] == [0.0] * 3
    # The next outlier right after one: the fast average is now far below the slow one, and the
    # share is AMCL's 1 - w_fast / w_slow.
    r2 = Recovery()
    for _ in range(50):
        r2.share(GOOD)
    r2.share(OUTLIER)
    share = r2.share(OUTLIER)
    assert share == pytest.approx(1.0 - math.exp(r2.fast - r2.slow))
    assert share > 0.99


def test_the_averages_start_as_the_mean_of_the_fits_so_far():
    r = Recovery(alpha_slow=0.01, alpha_fast=0.3)
    for fit in (-8.0, -2.0, -2.0):
        assert r.share(fit) == 0.0
    assert r.slow == pytest.approx(-4.0) and r.fast == pytest.approx(-4.0)
    r.reset()
    assert r.count == 0 and r.share(GOOD) == 0.0 and r.slow == GOOD


def test_ratio_zero_never_mixes_in():
    r = Recovery(ratio=0.0)
    for _ in range(20):
        r.share(GOOD)
    assert all(r.share(OUTLIER) == 0.0 for _ in range(20))


@pytest.mark.parametrize('kwargs, message', [
    (dict(alpha_slow=0.0), 'recovery_alpha_slow must be in'),
    (dict(alpha_fast=1.5), 'recovery_alpha_fast must be in'),
    (dict(ratio=1.0), 'recovery_ratio must be in'),
    (dict(ratio=math.nan), 'recovery_ratio must be in'),
])
def test_bad_settings(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Recovery(**kwargs)
