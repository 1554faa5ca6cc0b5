"""The search's plot: each trial's success rate (and the best so far) against the trial number, the
confirmation runs of the leading trials, and the chosen trial's Table 4 beside it (its
confirmation's where it was confirmed, as in the profile's header; matplotlib, off screen)."""

from __future__ import annotations

import os

from ozomapf.twin.tables import format_table

from .search import SearchResult


def best_text(result: SearchResult) -> str:
    """The text beside the plot: the chosen trial (:attr:`SearchResult.best`, the one the profile
    holds), its search count, its confirmation count and its table (the confirmation's where it
    was confirmed)."""
    top, shown = result.best, result.best_shown
    text = f"best: trial {top.number}, {top.successes}/{top.runs} in the search"
    if shown is not top:
        text += f",\n{shown.successes}/{shown.runs} confirmed on fresh seeds (below)"
    text += "\n\n"
    if shown.evaluation is not None:
        text += format_table(shown.evaluation.rows())
    return text


def plot_search(result: SearchResult, path: str | os.PathLike[str], *, footnote: str = "") -> None:
    import matplotlib

    matplotlib.use("Agg", force=True)
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10.0, 4.0), dpi=150)
    ax, tab = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.4, 1.0]})
    trials = result.trials
    xs = [t.number for t in trials]
    rates = [t.rate for t in trials]
    best: list[float] = []
    for r in rates:
        best.append(max(r, best[-1]) if best else r)
    ax.plot(xs, rates, "o", markersize=3, color="#4a7ab5", label="trial")
    ax.step(xs, best, where="post", color="#c0392b", label="best so far")
    if result.confirmed:
        numbers = sorted(result.confirmed)
        ax.plot(
            numbers,
            [result.confirmed[n].rate for n in numbers],
            "x",
            markersize=5,
            color="#1e8449",
            label="confirmed (fresh seeds)",
        )
    ax.set_xlabel("trial")
    ax.set_ylabel("success rate (all plans)")
    ax.set_ylim(min([*rates, 0.8]) - 0.02, 1.01)
    ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)
    tab.axis("off")
    if trials:
        tab.text(0.0, 1.0, best_text(result), va="top", ha="left", family="monospace", fontsize=7)
    if footnote:
        fig.text(0.01, 0.01, footnote, fontsize=6, color="#555555")
    fig.tight_layout(rect=(0, 0.04 if footnote else 0, 1, 1))
    fig.savefig(os.fspath(path))
