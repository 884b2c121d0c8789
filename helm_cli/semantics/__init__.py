"""Semantics: progression under both execution semantics, and plan validity."""
