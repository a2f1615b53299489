"""Ruge & Birk (2007) reproduced: ``paper`` computes Table 1, Figs. 3-6 and
the fit comparisons against the exact yardstick; ``plots`` draws them."""
