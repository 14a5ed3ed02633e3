"""A browser's localStorage for panel tests: it returns what a client would send back (untrusted)."""

from __future__ import annotations


class FakeStorage:
    """Stands in for a browser's localStorage: what a client sends back is untrusted."""

    def __init__(self, value):
        self.value, self.saved = value, None

    def get_item(self, key, timeout=None):
        return self.value

    def set_item(self, key, value):
        self.saved = value
