"""The concept questions' and the inventory's counts, as the README quotes them."""

from __future__ import annotations


def concept_counts() -> str:
    """How many concept questions, inventory items and topics the content holds."""
    from lessons import concepts, inventory

    return (
        f"{len(concepts.bank())} concept questions bound to the arm's state; {len(inventory.items())} "
        f"inventory items over {len({i.topic for i in inventory.items()})} topics"
    )
