import numpy as np
import pytest

from lab4.common import bounded_record
from lab4.common.bounded_record import Quantiles, SortedGaps, Thinned


def test_quantiles_agree_with_numpy_within_half_a_bucket():
    rng = np.random.default_rng(3)
    values = np.concatenate([rng.lognormal(-7.0, 1.5, 20000), [0.0] * 50])
    q = Quantiles()
    for v in values:
        q.add(v)
    assert len(q) == len(values)
    for p in (1, 50, 90, 99):
        assert q.percentile(p) == pytest.approx(np.percentile(values, p),
                                                rel=(bounded_record.RATIO - 1) / 2)
    assert q.percentile(0) == values.min() and q.percentile(100) == values.max()
    # 20,050 values in a few hundred counts.
    assert len(q.counts) < 1000


def test_quantiles_of_nothing_and_of_one_value():
    q = Quantiles()
    assert np.isnan(q.percentile(50))
    q.add(0.004)
    assert q.percentile(1) == q.percentile(99) == 0.004


def test_quantiles_do_not_grow_with_the_stream():
    q = Quantiles()
    for n in range(200000):
        q.add(1e-4 * (1 + n % 977))
    held = len(q.counts)
    for n in range(200000):
        q.add(1e-4 * (1 + n % 977))
    assert len(q.counts) == held and len(q) == 400000
    assert held <= np.log(977) / np.log(bounded_record.RATIO) + 2


def test_sorted_gaps_are_the_gaps_of_the_sorted_stream():
    rng = np.random.default_rng(5)
    stamps = np.cumsum(rng.exponential(0.03, 5000))
    # Two threads' stamps, a few places out of order.
    arrived = stamps.copy()
    for n in range(0, len(arrived) - 3, 7):
        arrived[n], arrived[n + 2] = arrived[n + 2], arrived[n]
    gaps = SortedGaps()
    for v in arrived:
        gaps.add(v)
    exact = np.diff(np.sort(arrived))
    result = gaps.finished()
    assert len(result) == len(exact)
    for p in (1, 50, 99):
        assert result.percentile(p) == pytest.approx(np.percentile(exact, p), rel=0.005)
    # finished() leaves the stream as it was: it can go on.
    gaps.add(stamps[-1] + 1.0)
    assert len(gaps.finished()) == len(exact) + 1


def test_thinned_keeps_at_most_capacity_evenly_spaced_and_the_latest():
    for count in (1, 2, 7, 8, 9, 100, 1000, 12345):
        t = Thinned(8)
        for n in range(count):
            t.add(n)
        items = t.items()
        assert len(items) <= 8 and items[0] == 0 and items[-1] == count - 1
        inner = items[:-1] if (count - 1) % t.stride else items
        assert inner == list(range(0, count, t.stride))
        assert count < 8 or len(items) >= 4


def test_thinned_needs_room_for_two():
    with pytest.raises(ValueError):
        Thinned(1)
