"""The one plotting helper every figure of the project uses (matplotlib is the
optional extra ``plot``): grid, legend, layout, save, close."""
from __future__ import annotations

__all__ = ["finish"]


def finish(fig, axes, path, *, legend: bool = True):
    """Grid and (``legend``) a legend on every axis that has labelled artists, then save
    the figure (120 dpi) and close it."""
    import matplotlib.pyplot as plt

    for ax in axes:
        ax.grid(True, alpha=0.3, which="both")
        if legend and ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
