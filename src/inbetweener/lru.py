"""A bounded cache that forgets the least recently used entry: compiled tracks, drawing resources,
a studio's viewport frames, a cluster worker's scenes."""

from __future__ import annotations

from collections import OrderedDict


class LRU:
    """At most ``size`` entries; reading or writing one makes it the most recent."""

    def __init__(self, size: int):
        self.size, self._items = size, OrderedDict()

    def get(self, key, default=None):
        if key not in self._items:
            return default
        self._items.move_to_end(key)
        return self._items[key]

    def put(self, key, value):
        """Keep ``value`` under ``key`` (forgetting the least recent entry beyond ``size``); returns it."""
        self._items[key] = value
        self._items.move_to_end(key)
        if len(self._items) > self.size:
            self._items.popitem(last=False)
        return value

    def __len__(self) -> int:
        return len(self._items)
