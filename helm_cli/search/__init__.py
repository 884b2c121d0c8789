"""Explanation search: one module per method over the shared :class:`ExplanationProblem`."""
