"""Regression checks of batch results against accepted ones (``batch --expect``)."""
