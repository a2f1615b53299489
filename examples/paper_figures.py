"""Reproduce Table 1 and Figs. 3-5 of Ruge & Birk (2007) and measure the
paper's time-domain boundary against the exact yardstick.

    python examples/paper_figures.py [OUT_DIR]
"""
from __future__ import annotations

import sys

from infinite_beam.reproduction.paper import reproduce_paper


def main(show_plot: bool = False, out_dir: str = "paper_out") -> dict:
    result = reproduce_paper(out_dir)
    if show_plot:  # pragma: no cover - interactive
        import matplotlib.image as mpimg
        import matplotlib.pyplot as plt

        plt.imshow(mpimg.imread(f"{out_dir}/fig5.png"))
        plt.axis("off")
        plt.show()
    return result


if __name__ == "__main__":
    main(out_dir=sys.argv[1] if len(sys.argv) > 1 else "paper_out")
