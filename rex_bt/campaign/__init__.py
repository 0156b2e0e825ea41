"""Campaigns: every world x strategy x rulebook, run headless in parallel, summarised, plotted."""
