"""What a long run keeps of figures that come with every message, in memory that does not grow
with the run: a live node on a robot may run for hours at 30 messages a second.

Quantiles: the distribution of a stream of non-negative numbers (seconds) as counts in
logarithmic buckets, each RATIO wide (1 % apart), from LOWEST to HIGHEST: percentile() of the
whole stream within half a bucket (0.5 %) of numpy's, exact at the smallest and the largest
value, in at most a few thousand counts however long the stream.

Thinned: a sequence kept evenly thinned: every item until CAPACITY are held, then every second
one, every fourth..., so at most CAPACITY items, evenly spaced over the whole run, and always
the latest.
"""
import bisect
import heapq
import math

RATIO = 1.01
LOWEST = 1e-9
HIGHEST = 1e6
CAPACITY = 32768


class Quantiles(object):
    """Counts of the values in buckets [LOWEST RATIO^b, LOWEST RATIO^(b + 1)); values below
    LOWEST (0 included) in one bucket of their own, above HIGHEST in the top one."""

    def __init__(self):
        self.counts = {}
        self.count = 0
        self.smallest = math.inf
        self.largest = -math.inf
        self._per_bucket = 1.0 / math.log(RATIO)
        self._top = int(math.log(HIGHEST / LOWEST) * self._per_bucket)

    def __len__(self):
        return self.count

    def add(self, value):
        value = float(value)
        bucket = (-1 if not value >= LOWEST
                  else min(int(math.log(value / LOWEST) * self._per_bucket), self._top))
        self.counts[bucket] = self.counts.get(bucket, 0) + 1
        self.count += 1
        self.smallest = min(self.smallest, value)
        self.largest = max(self.largest, value)

    def copy(self):
        other = Quantiles()
        other.counts, other.count = dict(self.counts), self.count
        other.smallest, other.largest = self.smallest, self.largest
        return other

    def percentile(self, q):
        """The q-th percentile (0..100) as numpy's default (linear between the two nearest
        ranks), each rank's value its bucket's geometric centre held to [smallest, largest];
        NaN for no values."""
        if not self.count:
            return float('nan')
        rank = q / 100.0 * (self.count - 1)
        low = math.floor(rank)
        buckets = sorted(self.counts)
        ends = []
        total = 0
        for bucket in buckets:
            total += self.counts[bucket]
            ends.append(total)
        a, b = (self._value(buckets[bisect.bisect_right(ends, r)], r)
                for r in (low, min(low + 1, self.count - 1)))
        return a + (b - a) * (rank - low)

    def _value(self, bucket, rank):
        """The value of rank `rank` in `bucket`: the smallest or the largest exactly, else the
        bucket's geometric centre held to them."""
        if rank == 0:
            return self.smallest
        if rank == self.count - 1:
            return self.largest
        centre = 0.0 if bucket < 0 else LOWEST * RATIO ** (bucket + 0.5)
        return min(max(centre, self.smallest), self.largest)


class SortedGaps(object):
    """The gaps between consecutive values of a stream that comes nearly sorted (each value at
    most WINDOW places early or late: arrivals stamped on two threads), as Quantiles: the gaps
    of the sorted stream, as numpy.diff(numpy.sort(values)) would give them."""

    WINDOW = 64

    def __init__(self):
        self.gaps = Quantiles()
        self._held = []
        self._last = None

    def add(self, value):
        heapq.heappush(self._held, value)
        if len(self._held) > self.WINDOW:
            value = heapq.heappop(self._held)
            if self._last is not None:
                self.gaps.add(value - self._last)
            self._last = value

    def finished(self):
        """The Quantiles of every gap, the values still held included (the stream goes on)."""
        gaps = self.gaps.copy()
        last = self._last
        for value in sorted(self._held):
            if last is not None:
                gaps.add(value - last)
            last = value
        return gaps


class Thinned(object):
    """At most `capacity` of the items added, evenly spaced: items 0, s, 2 s, ... (s doubling
    each time the list fills), and the latest."""

    def __init__(self, capacity=CAPACITY):
        if capacity < 2:
            raise ValueError('capacity must be at least 2, got %r' % (capacity,))
        self.capacity = capacity
        self.stride = 1
        self.count = 0
        self._items = []
        self._latest = None

    def add(self, item):
        if self.count % self.stride == 0:
            self._items.append(item)
            if len(self._items) == self.capacity:
                del self._items[1::2]
                self.stride *= 2
        self.count += 1
        self._latest = item

    def items(self):
        """The items kept, in order, the latest last."""
        if not self.count or (self.count - 1) % self.stride == 0:
            return list(self._items)
        return self._items + [self._latest]
