"""The bounded cache: it holds at most its size, and forgets the least recently used entry first."""

from hypothesis import given
from hypothesis import strategies as st

from inbetweener.lru import LRU


@given(st.integers(1, 4), st.lists(st.tuples(st.booleans(), st.integers(0, 6)), max_size=40))
def test_it_forgets_the_least_recently_used_entry(size, steps):
    cache, order = LRU(size), []  # order: a plain list, most recent last
    for write, key in steps:
        if write:
            assert cache.put(key, key * 10) == key * 10
            order = [k for k in order if k != key] + [key]
            order = order[-size:]
        else:
            assert cache.get(key) == (key * 10 if key in order else None)
            if key in order:
                order = [k for k in order if k != key] + [key]
        assert len(cache) == len(order) <= size
    assert all(cache.get(k) == k * 10 for k in order)
