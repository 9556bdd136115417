"""Fits on saved runs, one module per scenario; they read run directories only."""
