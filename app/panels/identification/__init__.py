"""The Identification lab tab: trajectory design, estimation, Monte Carlo, closed loop, recordings."""
