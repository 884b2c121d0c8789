"""Shipped examples and the scenarios `helm-cli demo` runs over them."""
