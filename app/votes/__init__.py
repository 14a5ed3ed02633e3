"""Peer instruction in the lecture hall (issue 23): concept questions voted on the live arm, and the
concept inventory taken pre and post.

- ``rounds``: a round's state machine and what its votes say (histogram, switch matrix), no viser;
- ``inventory_run``: the inventory's answers in the hall, as its CSV rows, no viser;
- ``views``: the HTML of a voter's box and of the teacher's panel, the QR code of the students' address;
- ``hall``: the teacher's panel and each tab's voting box on viser, the relay of votes.

The questions and the inventory are teaching content (``lessons.concepts``, ``lessons.inventory``).
"""

from .hall import Votes

__all__ = ["Votes"]
