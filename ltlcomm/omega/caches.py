"""The translation's remembered results, and :func:`clear_caches` to forget them.

The tableau pipeline remembers what it computes again and again within and across
translations: the rewritten formula, minimised and pruned guards, prime covers, exclusive
restrictions, letter classes and the letters each guard reads. The caches are bounded
and only ever give back what would be computed again, so clearing them changes no
result, only the time: a benchmark that repeats a translation clears them before each
run, so that the repeats measure the translation and not the caches.

Examples
--------
>>> from ltlcomm.omega import translate
>>> a = translate("G(a -> F b)", "tableau")
>>> clear_caches()
>>> b = translate("G(a -> F b)", "tableau")
>>> (a.num_states, a.edges) == (b.num_states, b.edges)
True
"""

from __future__ import annotations

__all__ = ["clear_caches"]


def clear_caches() -> None:
    """Empty every cache of the translation pipeline (see the module docstring)."""
    from ltlcomm.omega import determinism, guard, letters, simulation
    from ltlcomm.omega.tableau import rewritten

    rewritten.cache_clear()
    simulation.minimized.cache_clear()
    simulation._pruned.cache_clear()
    letters._LETTER_CLASSES.clear()
    letters._LETTER_BITS.clear()
    letters._holding.cache_clear()
    guard._restricted.cache_clear()
    guard._prime_cover.cache_clear()
    determinism._KNOWN.clear()
